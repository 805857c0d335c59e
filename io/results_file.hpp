#pragma once
/// The results file of a run (results.h5, HDF5): run metadata, time series, per-window profiles,
/// constants and particle snapshots. Dataset by dataset layout and units: docs/outputs.md.
#include <concepts>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/xdmf.hpp"

namespace pressdem {

class ParticleStore;

/// Run metadata, written once as attributes of the root group.
struct RunInfo {
  std::string engine_version;  ///< attribute engine_version
  std::string git_commit;      ///< attribute git_commit
  std::string scene_text;      ///< the scene file as read (attribute scene)
  int threads = 1;             ///< OpenMP threads (attribute threads)
  std::string start_time;      ///< ISO 8601 UTC, YYYY-MM-DDThh:mm:ssZ (attribute start_time)
};

/// Writer of one results file. Time series and per-window rows are buffered in memory and written
/// a chunk at a time; flush() puts everything complete on disk. Every failure throws
/// std::runtime_error naming the file and the HDF5 object, or "cannot write PATH: REASON" when the
/// storage failed (a full disk); HDF5 prints nothing itself. Not thread safe.
class ResultsFile {
 public:
  /// Creates path (replacing an existing file) and writes the run metadata.
  static ResultsFile create(const std::string& path, const RunInfo& info);
  /// Reopens a results file to continue a run after a restart: later appends extend the existing
  /// datasets, snapshots continue the numbering. Repairs what a kill during a flush can leave: time
  /// series are cut to the shortest, /windows/* and the per-window datasets (every growing 2-D
  /// dataset) to the shortest of /windows/*, an unfinished snapshot group is removed.
  static ResultsFile open_append(const std::string& path);
  /// Drops what was recorded after `step`, for a run that restarts from a checkpoint of that step:
  /// time series rows whose /timeseries/step is larger, windows whose step_end is larger together
  /// with their rows of every per-window dataset, and snapshots of later steps. Then flushes.
  void truncate_after(std::int64_t step);

  ResultsFile(ResultsFile&&) noexcept;
  /// Closes the file assigned over first.
  ResultsFile& operator=(ResultsFile&&) noexcept;
  /// Calls close(); a failure there is reported on stderr.
  ~ResultsFile();

  /// Stages the value of /timeseries/<name> (unit: e.g. "Pa", "s", "1") for the open row.
  /// Every series must get one value per row, from the first row on; end_row() commits the row.
  void append_series(std::string_view name, double value, std::string_view unit);
  /// Commits the open row: all /timeseries datasets grow by one value. Throws, naming them, when
  /// series known to the file got no value in this row.
  void end_row();
  /// Number of committed time series rows, those of earlier runs of the file included.
  std::size_t series_rows() const;

  /// Appends one row to the 2-D dataset at path ([window, bin], unit attribute), creating it and its
  /// groups on the first call, with the attribute `columns` (one name per column) when columns are
  /// given. Every row of a dataset must have the same length.
  void append_row(const std::string& path, std::span<const double> row, const std::string& unit,
                  std::span<const std::string> columns = {});
  /// Appends one window to /windows/step_begin, step_end (int64) and time_begin, time_end (s).
  void append_window(std::int64_t step_begin, std::int64_t step_end, double time_begin, double time_end);

  /// Writes a constant 1-D dataset (e.g. /bin_edges in m); an existing one of the same length is
  /// overwritten.
  void write_array(const std::string& path, std::span<const double> values, const std::string& unit);
  /// Writes (or replaces) attribute name of the existing group or dataset object ("/" is the root).
  void write_attribute(const std::string& object, const std::string& name, const std::string& value);
  void write_attribute(const std::string& object, const std::string& name, const char* value) {
    write_attribute(object, name, std::string(value));
  }
  void write_attribute(const std::string& object, const std::string& name, double value);
  /// A 1-D array of fixed-length UTF-8 strings (h5py reads it as an array of bytes).
  void write_attribute(const std::string& object, const std::string& name, std::span<const std::string> values);
  /// Integers are stored as int64.
  template <std::integral T>
  void write_attribute(const std::string& object, const std::string& name, T value) {
    write_int_attribute(object, name, static_cast<std::int64_t>(value));
  }

  /// Writes /snapshots/NNNNNN (NNNNNN: the snapshot's index, not the step) with position, velocity,
  /// omega [N,3], radius [N], id [N] and attributes step, time (s). Rows are in id order (row k is
  /// particle id k, whatever its storage slot), so id is 0..N-1 and serves the XDMF file as the
  /// vertex list; throws unless the store's ids are 0..N-1. Returns the snapshot's description.
  SnapshotInfo write_snapshot(std::int64_t step, double time, const ParticleStore& particles);
  /// Every snapshot of the file in order, those of earlier runs of the file included.
  const std::vector<SnapshotInfo>& snapshots() const;

  /// Writes the buffered rows and H5Fflush-es: a process killed after it returns leaves a readable
  /// file holding everything appended before (values staged for an open row are not part of it).
  void flush();
  /// flush(), then closes the file; the object cannot be used afterwards. After a failed HDF5 call
  /// it only closes (the failure was reported by the call that threw).
  void close();
  /// Closes without writing the rows buffered since the last flush, quietly: for a run that stops
  /// on an error, whose file keeps what the last flush put on disk.
  void abandon() noexcept;
  const std::string& path() const;

 private:
  struct State;
  ResultsFile(std::string path, std::unique_ptr<State> state);
  State& state() const;
  void close_reporting() noexcept;
  void write_int_attribute(const std::string& object, const std::string& name, std::int64_t value);
  std::string path_;
  std::unique_ptr<State> s_;
};

}  // namespace pressdem
