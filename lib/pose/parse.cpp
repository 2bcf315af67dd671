// parse(): validation, then peaks -> limb candidates -> association -> frame
// pixels. The steps live in peaks.cpp, limbs.cpp and association.cpp.
#include "pose/parse.h"

namespace pose {

ParseParams ParseParams::defaults_for(ModelType type) {
  const DefaultThresholds &d = model_def(type).defaults;
  ParseParams p;
  p.peak_threshold = d.peak_threshold;
  p.paf_threshold = d.paf_threshold;
  p.min_above_fraction = d.min_above_fraction;
  p.min_parts = d.min_parts;
  p.min_score = d.min_score;
  return p;
}

const char *parse_status_name(ParseStatus status) {
  switch (status) {
    case ParseStatus::kOk: return "ok";
    case ParseStatus::kEmptyTensor: return "empty-tensor";
    case ParseStatus::kChannelMismatch: return "channel-mismatch";
    case ParseStatus::kNonFinite: return "non-finite";
    case ParseStatus::kBadParams: return "bad-params";
  }
  return "unknown";
}

}  // namespace pose
