#pragma once
// The names of the ops recorded (RECORD_FUNCTION, torch's and zoo's own
// kernels') on the calling thread while f runs: which path a call took.
#include <functional>
#include <set>
#include <string>

#include <ATen/record_function.h>

namespace zoo::testing {

inline std::set<std::string> ops_run(const std::function<void()>& f) {
  static thread_local std::set<std::string>* recorded = nullptr;
  std::set<std::string> names;
  recorded = &names;
  auto handle = at::addThreadLocalCallback(at::RecordFunctionCallback(
      [](const at::RecordFunction& fn) -> std::unique_ptr<at::ObserverContext> {
        if (recorded) recorded->insert(fn.name());
        return nullptr;
      }));
  f();
  at::removeCallback(handle);
  recorded = nullptr;
  return names;
}

}  // namespace zoo::testing
