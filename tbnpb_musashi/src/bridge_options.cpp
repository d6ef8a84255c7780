#include "tbnpb_musashi/bridge_options.h"

#include <cmath>
#include <set>

namespace tbnpb_musashi {

std::string BridgeOptions::validate() const {
  if (joints.empty()) return "'~joints' is empty";
  if (std::set<std::string>(joints.begin(), joints.end()).size() != joints.size()) {
    return "'~joints' names a joint twice";
  }
  if (!(std::isfinite(command_rate) && command_rate > 0 && std::isfinite(resend_rate) && resend_rate > 0 &&
        std::isfinite(stale_after) && stale_after > 0)) {
    return "'~command_rate', '~resend_rate' and '~stale_after' must be > 0";
  }
  if (lcm_url.empty()) return "'~lcm_url' must not be empty";
  if (command_channel.empty() || state_channel.empty() || conversion_service.empty()) {
    return "'~command_channel', '~state_channel' and '~conversion_service' must not be empty";
  }
  if (command_channel == state_channel) return "'~command_channel' and '~state_channel' must differ";
  return "";
}

}  // namespace tbnpb_musashi
