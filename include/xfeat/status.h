// Result of a runtime call that can fail on its inputs. The message lives inside the object, so
// reporting an error never allocates (the runtime has no heap after construction).
#pragma once

#include <cstdarg>
#include <cstdio>

namespace xfeat {

class Status {
 public:
  static Status ok() { return Status(); }
  static Status error(const char* format, ...) __attribute__((format(printf, 1, 2))) {
    Status s;
    s.ok_ = false;
    va_list args;
    va_start(args, format);
    std::vsnprintf(s.message_, sizeof s.message_, format, args);
    va_end(args);
    return s;
  }

  bool is_ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const char* message() const { return ok_ ? "ok" : message_; }

 private:
  bool ok_ = true;
  char message_[240] = {};
};

}  // namespace xfeat
