// Uses the installed generators (mdnpg::testing): a user's property over generated models, run
// with rc::check, and a false one that must be refuted; prints both outcomes for the package test.
#include <rapidcheck.h>

#include <cmath>
#include <cstdio>

#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/testing/generators.hpp"

int main() {
  using namespace mdnpg;
  const bool bounded = rc::check("|V| <= H max|r|", [](const tabular::TabularMdp& m) {
    const auto pi = *testing::gen_policy(m.num_states(), m.num_actions());
    const auto rr = m.reward_range();
    RC_ASSERT(std::abs(tabular::value(m, pi)) <=
              m.horizon() * std::max(std::abs(rr.min), std::abs(rr.max)) * (1 + 1e-12) + 1e-300);
  });
  const bool false_lemma = rc::check("V >= 0 (false)", [](const tabular::TabularMdp& m) {
    RC_ASSERT(tabular::value(m, *testing::gen_policy(m.num_states(), m.num_actions())) >= 0.0);
  });
  std::printf("property %s\nfalse_lemma %s\n", bounded ? "holds" : "fails", false_lemma ? "holds" : "refuted");
  return 0;
}
