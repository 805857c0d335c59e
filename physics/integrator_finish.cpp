#include "physics/integrator.hpp"

#include "physics/engine_state.hpp"

namespace pressdem {

void finish_block(EngineState& engine, std::size_t b, bool kick) { engine.config.damping.finish_block(engine, b, kick); }

}  // namespace pressdem
