#include "pose/net/shared_instance.h"

namespace pose {

namespace {

const InstanceSetting *find_setting(const InstanceSettings &settings, const std::string &name) {
  for (const InstanceSetting &s : settings)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

std::string instance_conflict(const std::string &name, const std::string &creator,
                              const InstanceSettings &have, const std::string &user,
                              const InstanceSettings &wanted) {
  std::string theirs, ours;
  auto add = [](std::string *to, const std::string &setting, const std::string &value) {
    *to += (to->empty() ? "" : ", ") + setting + "=" + value;
  };
  for (const InstanceSetting &w : wanted) {
    const InstanceSetting *h = find_setting(have, w.name);
    const std::string had = h ? h->value : std::string("(unset)");
    if (h && h->value == w.value) continue;
    add(&theirs, w.name, had);
    add(&ours, w.name, w.value);
  }
  for (const InstanceSetting &h : have) {
    if (find_setting(wanted, h.name)) continue;
    add(&theirs, h.name, h.value);
    add(&ours, h.name, "(unset)");
  }
  if (theirs.empty()) return std::string();
  return "instance '" + name + "' was created by " + creator + " with " + theirs + "; " + user +
         " asks for " + ours;
}

}  // namespace pose
