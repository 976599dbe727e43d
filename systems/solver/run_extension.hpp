#pragma once
/// \file run_extension.hpp
/// Extending a checkpointed run (`swsph run --restart FILE --end T [--set time.output_times=[...]]`): the
/// continued run is the checkpoint's case (text and overrides) with the changes appended to its overrides,
/// so the checkpoints it writes carry them and can be extended again. Only when and what is written may
/// change: time.end, time.output_interval, time.output_times (which adds to the checkpoint's output times)
/// and output.vtu_times; everything else stays as the checkpoint says. The old end stays an output time
/// (added to time.output_times), and the output times up to the restart must be those of the checkpoint's
/// case (time.output_interval may change only where that holds), so the frames
/// written before keep their numbers and the continuation steps exactly as a run made to T in one go with
/// those output times.

#include <string>
#include <vector>

#include "systems/setup/case_file.hpp"

namespace swsph::systems {

/// The keys a restart may change.
const std::vector<std::string>& extendable_keys();

/// The case of a run continued from a checkpoint of `saved` with `changes` ("table.key=value", keys from
/// extendable_keys()). Throws engine::input_error naming the option for any other key, or the case error
/// of a bad value.
case_config extended_case(const case_config& saved, const std::vector<std::string>& changes);

/// Checks that `extended` can continue `saved` from its checkpoint at simulated time `t_restart`: its end is
/// later, and its output times up to t_restart are those of `saved`. Throws engine::input_error saying which.
void check_extension(const case_config& saved, const case_config& extended, double t_restart);

}  // namespace swsph::systems
