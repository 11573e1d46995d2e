// An environment variable set (or unset) for one scope, its previous value
// restored at the end: for tests of BFAR_THREADS, BFAR_AVX512_SCREEN and the
// like. Tests in one process run one at a time, so nothing else reads the
// variable meanwhile.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace bfar::test {

class ScopedEnv {
 public:
  /// value null: unset for the scope.
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    set(value);
  }
  ~ScopedEnv() { set(old_ ? old_->c_str() : nullptr); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  void set(const char* value) const {
    if (value != nullptr)
      ::setenv(name_.c_str(), value, 1);
    else
      ::unsetenv(name_.c_str());
  }

  std::string name_;
  std::optional<std::string> old_;
};

}  // namespace bfar::test
