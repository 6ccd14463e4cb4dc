#include <inkmat/core/error.h>

namespace inkmat {

void check_failed(const char* expr, const char* file, int line, const std::string& detail) {
  std::ostringstream os;
  os << "internal check failed: " << expr << " at " << file << ":" << line;
  if (!detail.empty()) os << " (" << detail << ")";
  throw std::logic_error(os.str());
}

}  // namespace inkmat
