#pragma once
/// The variants of the linear law that the batch kernels' tests compare contact by contact with the
/// scalar law (kn = ks = 2000 N/m, mu = 0.3): elastic-frictional, with viscous dashpots (damping
/// ratio 0.2), and viscous with pulling allowed (0.9).
#include <array>

#include "physics/contact_law.hpp"

namespace pressdem::test {

inline std::array<LinearContactLaw, 3> batch_test_laws() {
  LinearContactLaw elastic;
  elastic.kn = 2000.0;
  elastic.ks = 2000.0;
  elastic.friction = 0.3;
  LinearContactLaw viscous = elastic;
  viscous.viscous_ratio = 0.2;
  LinearContactLaw pulling = elastic;
  pulling.viscous_ratio = 0.9;
  pulling.allow_pulling = true;
  return {elastic, viscous, pulling};
}

}  // namespace pressdem::test
