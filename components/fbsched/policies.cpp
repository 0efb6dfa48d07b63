#include "policies.hpp"

#include <iostream>

#if FBSCHED_HAVE_FUZZY
#include "fbsched/fuzzy/cli.hpp"
#include "fbsched/fuzzy/online_policy.hpp"
#endif

namespace fbsched::cli {

sched::PolicyRegistry policy_registry() {
  auto reg = sched::PolicyRegistry::builtin();
#if FBSCHED_HAVE_FUZZY
  fuzzy::register_policies(reg);
#endif
  return reg;
}

int fuzzy_table(const std::vector<std::string>& args) {
#if FBSCHED_HAVE_FUZZY
  return fuzzy::fuzzy_table_main(args, std::cout, std::cerr);
#else
  (void)args;
  std::cerr << "fbsched: fuzzy-table is not available in this build\n";
  return 1;
#endif
}

}  // namespace fbsched::cli
