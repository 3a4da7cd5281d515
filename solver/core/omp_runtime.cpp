#include "solver/core/omp_runtime.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"  // parallel_min_items

namespace tamale {

namespace {

// Set in the re-executed image (and inherited by its children): the policy in force was chosen by tamale.
constexpr const char* kMarker = "TAMALE_OMP_RUNTIME";

bool is_set(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

bool under_valgrind() {
  const char* p = std::getenv("LD_PRELOAD");
  return p != nullptr && std::strstr(p, "vgpreload") != nullptr;
}

}  // namespace

void setup_omp_runtime(int argc, char** argv, std::initializer_list<std::string_view> only_for) {
  if (only_for.size() > 0) {
    int i = 1;
    while (i < argc && argv[i][0] == '-') ++i;
    if (i == argc || std::find(only_for.begin(), only_for.end(), std::string_view(argv[i])) == only_for.end()) return;
  }
  if (is_set("OMP_WAIT_POLICY") || is_set("GOMP_SPINCOUNT")) return;  // the user's choice, or our re-executed image
  if (const char* d = std::getenv("TAMALE_OMP_DEFAULT"); d != nullptr && std::strcmp(d, "0") == 0) return;
  if (under_valgrind()) {  // the re-executed image would run natively; valgrind serialises threads anyway
    ::setenv(kMarker, "valgrind", 1);
    return;
  }
  ::setenv("GOMP_SPINCOUNT", kDefaultSpinCount, 1);
  ::setenv(kMarker, "reexec", 1);
  ::execv("/proc/self/exe", argv);
  // No /proc (or exec refused): run on with libgomp's default; say so, since a busy machine will be slow.
  const int err = errno;
  ::unsetenv("GOMP_SPINCOUNT");
  ::setenv(kMarker, "exec-failed", 1);
  std::fprintf(stderr, "tamale: could not re-execute with GOMP_SPINCOUNT=%s (%s); OpenMP keeps its default wait policy\n",
               kDefaultSpinCount, std::strerror(err));
}

std::string omp_wait_policy_description() {
  const char* marker = std::getenv(kMarker);
  const bool ours = marker != nullptr && std::strcmp(marker, "reexec") == 0;
  std::string s;
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
    if (is_set(name)) s += (s.empty() ? "" : " ") + std::string(name) + "=" + std::getenv(name);
  if (s.empty()) return std::string("libgomp default") + (marker != nullptr ? std::string(" (") + marker + ")" : "");
  return s + (ours ? " (tamale default)" : " (user)");
}

Index parallel_min_items() {
  static const Index value = [] {
    const char* env = std::getenv("TAMALE_PARALLEL_MIN_ITEMS");
    if (!env || !*env) return kDefaultParallelMinItems;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(env, &end, 10);
    if (errno != 0 || end == env || *end != '\0' || v < 0 || v > (1L << 30))
      throw InputError(std::string("environment variable TAMALE_PARALLEL_MIN_ITEMS=") + env +
                       ": expected a whole number of items from 0 to 1073741824");
    return static_cast<Index>(v);
  }();
  return value;
}

}  // namespace tamale
