#include "environment.h"

#include <cstdlib>
#include <string>

#include "meshemd/errors.h"

namespace meshemd::cli {

namespace {
const char* variable(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}
[[noreturn]] void bad(const char* name, const std::string& value, const char* takes) {
  throw InvalidInput("environment variable " + std::string(name) + "='" + value + "': takes " + takes);
}
}  // namespace

ProcessSetup setup_from_environment() {
  ProcessSetup s;
  if (const char* v = variable("MESHEMD_THREADS")) {
    char* end = nullptr;
    const long t = std::strtol(v, &end, 10);
    if (*end != '\0' || t < 1 || t > 64) bad("MESHEMD_THREADS", v, "a whole number from 1 to 64");
    s.policy.threads = static_cast<int>(t);
  }
  if (const char* v = variable("MESHEMD_ORDERING")) {
    const std::string o = v;
    if (o == "default")
      s.policy.ordering = Ordering::Default;
    else if (o == "amd")
      s.policy.ordering = Ordering::Amd;
    else if (o == "metis")
      s.policy.ordering = Ordering::Metis;
    else if (o == "metis-cholmod")
      s.policy.ordering = Ordering::MetisCholmod;
    else
      bad("MESHEMD_ORDERING", o, "default, amd, metis or metis-cholmod");
  }
  if (const char* v = variable("MESHEMD_AMALGAMATION")) {
    const std::string a = v;
    if (a == "auto")
      s.policy.wide_supernodes = true;
    else if (a == "cholmod")
      s.policy.wide_supernodes = false;
    else
      bad("MESHEMD_AMALGAMATION", a, "auto or cholmod");
  }
  if (const char* v = variable("MESHEMD_HUGE_PAGES")) {
    const std::string h = v;
    if (h == "0")
      s.runtime.huge_pages = false;
    else if (h != "1")
      bad("MESHEMD_HUGE_PAGES", h, "0 or 1");
  }
  return s;
}

}  // namespace meshemd::cli
