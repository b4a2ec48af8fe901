// worldgen_report.md: the command, how many candidates were drawn, kept and refused, and the
// refusals grouped by the validator's key and reason (numbers replaced by '#').
#include <sstream>

#include "vehicle/sim/worldgen/world_generator.h"

namespace tunnelfly::sim {
namespace {

void write_groups(std::ostream& out, const char* title, const ReasonTally& tally) {
  out << "\n## " << title << ": " << tally.total() << "\n\n";
  write_reason_table(out, tally);
}

}  // namespace

std::string generation_report_md(const GenerationResult& r, const std::string& command) {
  std::ostringstream out;
  int s_bends = 0, climbs = 0, squares = 0;
  for (const GeneratedWorld& w : r.worlds) {
    s_bends += w.params.has_s_bend() ? 1 : 0;
    climbs += w.params.climb_deg() != 0.0 ? 1 : 0;
    squares += w.params.section == CrossSection::kSquare ? 1 : 0;
  }
  out << "# World generator report\n\n"
      << "Command: `" << command << "`\n\n"
      << "Seed " << r.seed << ": " << r.candidates << " candidates drawn, " << r.worlds.size()
      << " kept, " << r.refused.total() << " refused by the validator, " << r.out_of_range.total()
      << " outside the generator's length range.\n\n"
      << "Kept: " << squares << " square, " << r.worlds.size() - squares << " circle; " << s_bends
      << " with an S-bend, " << climbs << " with a climb or descent.\n";
  write_groups(out, "Refused by the validator", r.refused);
  write_groups(out, "Outside the generator's range", r.out_of_range);
  return out.str();
}

}  // namespace tunnelfly::sim
