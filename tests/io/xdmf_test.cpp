/// write_xdmf: the file is well-formed XML, names datasets that exist in the results file with their
/// shapes, and its times are the snapshots' time attributes.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "core/particle_store.hpp"
#include "io/results_file.hpp"
#include "io/xdmf.hpp"
#include "tests/io/io_test_support.hpp"
#include "tests/io/mini_xml.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<hsize_t> dims_of(const std::string& text) {
  std::vector<hsize_t> dims;
  std::istringstream in(text);
  for (hsize_t d; in >> d;) dims.push_back(d);
  return dims;
}

std::string trimmed(const std::string& s) {
  const std::size_t first = s.find_first_not_of(" \n\t");
  return first == std::string::npos ? "" : s.substr(first, s.find_last_not_of(" \n\t") - first + 1);
}

/// Checks one DataItem: HDF format, "results.h5:/path" naming an existing dataset of these dims.
void check_item(hid_t h5, const XmlElement& item) {
  CHECK(item.attribute("Format") == "HDF");
  const std::string ref = trimmed(item.text);
  const std::size_t colon = ref.find(':');
  REQUIRE(colon != std::string::npos);
  CHECK(ref.substr(0, colon) == "results.h5");
  const std::string dataset = ref.substr(colon + 1);
  INFO(dataset);
  REQUIRE(path_exists(h5, dataset));
  CHECK(shape(h5, dataset) == dims_of(item.attribute("Dimensions")));
}

/// Checks the whole XDMF file against the results file; returns the number of snapshot grids.
std::size_t check_xdmf(const std::filesystem::path& xdmf, const std::string& h5_path) {
  const XmlElement root = MiniXml::parse(read_text(xdmf));
  CHECK(root.name == "Xdmf");
  const XmlElement& series = root.one("Domain").one("Grid");
  CHECK(series.attribute("GridType") == "Collection");
  CHECK(series.attribute("CollectionType") == "Temporal");
  const Handle file = open_read_only(h5_path);
  const hid_t h5 = file.get();
  const auto grids = series.all("Grid");
  for (const XmlElement* grid : grids) {
    const std::string group = grid->attribute("Name");
    INFO(group);
    REQUIRE(path_exists(h5, group));
    CHECK(std::strtod(grid->one("Time").attribute("Value").c_str(), nullptr) == read_attribute<double>(h5, group, "time"));
    const XmlElement& topology = grid->one("Topology");
    CHECK(topology.attribute("TopologyType") == "Polyvertex");
    const hsize_t n = shape(h5, group + "/position").at(0);
    CHECK(topology.attribute("NumberOfElements") == std::to_string(n));
    check_item(h5, topology.one("DataItem"));
    CHECK(topology.one("DataItem").text == "results.h5:" + group + "/id");
    CHECK(grid->one("Geometry").attribute("GeometryType") == "XYZ");
    check_item(h5, grid->one("Geometry").one("DataItem"));
    CHECK(grid->one("Geometry").one("DataItem").text == "results.h5:" + group + "/position");
    std::set<std::string> attributes;
    for (const XmlElement* a : grid->all("Attribute")) {
      const std::string& name = a->attribute("Name");
      attributes.insert(name);
      CHECK(a->attribute("AttributeType") == (name == "velocity" || name == "omega" ? "Vector" : "Scalar"));
      CHECK(a->attribute("Center") == "Node");
      check_item(h5, a->one("DataItem"));
      CHECK(a->one("DataItem").text == "results.h5:" + group + "/" + name);
    }
    CHECK(attributes == std::set<std::string>{"velocity", "omega", "radius", "id"});
  }
  return grids.size();
}

}  // namespace

TEST_CASE("xdmf: rewritten after each snapshot, well-formed, naming existing datasets and the snapshot times", "[io]") {
  const auto dir = output_dir("xdmf");
  const std::string h5 = (dir / "results.h5").string();
  const auto xdmf = dir / "particles.xdmf";
  ResultsFile f = ResultsFile::create(h5, RunInfo{"0.1.0", "abc", "scene", 1, "2026-01-01T00:00:00Z"});
  ParticleStore p;
  const double times[] = {0.0, 0.1, 1.0 / 3.0, 2.5e-7 * 3};
  for (int k = 0; k < 4; ++k) {
    p.add(Vec3(0.01 * k, 0.0, 0.0), Vec3::Zero(), 0.002, 1000.0);
    f.write_snapshot(1000 * k, times[k], p);
    f.flush();
    write_xdmf(xdmf.string(), "results.h5", f.snapshots());
    CHECK_FALSE(std::filesystem::exists(xdmf.string() + ".tmp"));
    CHECK(check_xdmf(xdmf, h5) == static_cast<std::size_t>(k + 1));
  }
  const XmlElement root = MiniXml::parse(read_text(xdmf));
  const auto grids = root.one("Domain").one("Grid").all("Grid");
  for (int k = 0; k < 4; ++k) CHECK(std::strtod(grids[k]->one("Time").attribute("Value").c_str(), nullptr) == times[k]);
}

TEST_CASE("xdmf: markup in names is escaped, failures name the file", "[io]") {
  const auto dir = output_dir("xdmf_escape");
  const auto xdmf = dir / "odd.xdmf";
  write_xdmf(xdmf.string(), "a&b<c>.h5", {SnapshotInfo{"/snapshots/000000", 0, 0.5, 2}});
  const XmlElement root = MiniXml::parse(read_text(xdmf));
  CHECK(root.one("Domain").one("Grid").one("Grid").one("Geometry").one("DataItem").text ==
        "a&b<c>.h5:/snapshots/000000/position");
  const std::string bad = (dir / "missing" / "particles.xdmf").string();
  CHECK_THROWS_WITH(write_xdmf(bad, "results.h5", {}), Catch::Contains(bad));
}

TEST_CASE("mini XML parser rejects malformed text", "[io]") {
  CHECK_NOTHROW(MiniXml::parse("<?xml version=\"1.0\"?><!DOCTYPE a SYSTEM \"a.dtd\" []><a x='1'><b/>t &amp; u</a>"));
  CHECK_THROWS(MiniXml::parse("<a><b></a></b>"));
  CHECK_THROWS(MiniXml::parse("<a x=1/>"));
  CHECK_THROWS(MiniXml::parse("<a x='1' x='2'/>"));
  CHECK_THROWS(MiniXml::parse("<a>&nbsp;</a>"));
  CHECK_THROWS(MiniXml::parse("<a/><b/>"));
  CHECK_THROWS(MiniXml::parse("<a>"));
}
