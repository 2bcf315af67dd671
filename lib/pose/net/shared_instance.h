// Named instances shared by several users in one process: the first user of a
// name creates the object with its settings, later users with the same
// settings get the same object, a later user whose settings differ is refused
// with a message naming both, and the object is freed when its last user lets
// go of it (std::shared_ptr). posepaf's `instance` property keeps one loaded
// network and inference pool per name this way.
//
// No GStreamer types.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace pose {

// One setting that defines an instance, as its user names it
// ("model", "/usr/share/.../x.xml").
struct InstanceSetting {
  std::string name;
  std::string value;
};
using InstanceSettings = std::vector<InstanceSetting>;

// Empty when `wanted` agrees with `have`; else a sentence naming every setting
// that differs, with both values and who set each:
//   instance 'cams' was created by posepaf0 with model=a.xml, net-height=368;
//   posepaf1 asks for model=b.pb, net-height=256
std::string instance_conflict(const std::string &name, const std::string &creator,
                              const InstanceSettings &have, const std::string &user,
                              const InstanceSettings &wanted);

template <class T>
class InstanceRegistry {
 public:
  // Makes the object on the first use of a name; nullptr and *error on failure.
  using Factory = std::function<std::shared_ptr<T>(std::string *error)>;

  struct Lease {
    std::shared_ptr<T> object;  // nullptr: refused or not made (see error)
    bool created = false;       // this call made it
    std::string creator;        // who made it
  };

  // The object called `name`: the live one if its settings match, else a new
  // one from `make` when none is alive. Users of one name wait for each other
  // (the object is made once); other names are not held up by the making.
  Lease acquire(const std::string &name, const std::string &user, const InstanceSettings &settings,
                const Factory &make, std::string *error) {
    std::shared_ptr<Slot> slot;
    {
      std::lock_guard<std::mutex> l(mutex_);
      for (auto it = slots_.begin(); it != slots_.end();) {  // forget the freed ones
        std::lock_guard<std::mutex> sl(it->second->mutex);
        if (it->second->object.expired() && it->first != name)
          it = slots_.erase(it);
        else
          ++it;
      }
      std::shared_ptr<Slot> &s = slots_[name];
      if (!s) s = std::make_shared<Slot>();
      slot = s;
    }
    std::lock_guard<std::mutex> sl(slot->mutex);
    Lease lease;
    if (std::shared_ptr<T> live = slot->object.lock()) {
      const std::string conflict =
          instance_conflict(name, slot->creator, slot->settings, user, settings);
      if (!conflict.empty()) {
        *error = conflict;
        return lease;
      }
      lease.object = std::move(live);
      lease.creator = slot->creator;
      return lease;
    }
    std::shared_ptr<T> made = make(error);
    if (!made) return lease;
    ++made_;
    slot->object = made;
    slot->creator = user;
    slot->settings = settings;
    lease.object = std::move(made);
    lease.created = true;
    lease.creator = user;
    return lease;
  }

  // How many objects were made since the process started (one per name while
  // its users overlap).
  size_t made() {
    std::lock_guard<std::mutex> l(mutex_);
    return made_;
  }
  // How many names have a live object.
  size_t alive() {
    std::lock_guard<std::mutex> l(mutex_);
    size_t n = 0;
    for (auto &kv : slots_) {
      std::lock_guard<std::mutex> sl(kv.second->mutex);
      if (!kv.second->object.expired()) ++n;
    }
    return n;
  }

 private:
  struct Slot {
    std::mutex mutex;  // held while the object is made
    std::weak_ptr<T> object;
    std::string creator;
    InstanceSettings settings;
  };
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Slot>> slots_;
  size_t made_ = 0;
};

}  // namespace pose
