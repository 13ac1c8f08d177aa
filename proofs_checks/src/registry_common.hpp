// Private helpers of the registry files (registry_*.cpp): how a statement's check is applied to
// the suite's runs and ensembles. One definition each: the release and sanitizer builds compile a
// library's sources together (CMAKE_UNITY_BUILD).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/proofs_checks/path_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks::detail {

/// all += r.
inline void append(std::vector<CheckResult>& all, std::vector<CheckResult> r) {
  all.insert(all.end(), r.begin(), r.end());
}

/// The results of `res` labelled `label`: one statement of a family computed together (the
/// steps of a proof chain, a lemma and its condition).
inline std::vector<CheckResult> only_label(std::vector<CheckResult> res, const std::string& label) {
  std::vector<CheckResult> out;
  for (auto& x : res)
    if (x.label == label) out.push_back(std::move(x));
  return out;
}

using RunCheck = std::function<std::vector<CheckResult>(const RunInstance&, const PaperConstants&)>;
using RunProbeCheck =
    std::function<std::vector<CheckResult>(const RunInstance&, const PaperConstants&, const ProbeOptions&)>;
using EnsembleCheck = std::function<std::vector<CheckResult>(const Ensemble&, const PaperConstants&)>;

/// f(r, paper_constants(r)) on every run of the suite.
inline Statement on_runs(std::string label, std::string reference, CheckKind kind, RunCheck f) {
  return {std::move(label), std::move(reference), kind, [f](const SuiteContext& ctx) {
            std::vector<CheckResult> all;
            for (const auto& r : ctx.runs) append(all, f(r, paper_constants(r)));
            return all;
          }};
}

/// f(r, paper_constants(r), probes seeded by the suite seed) on every run, and with
/// `ensembles_too` also on the first run of each ensemble (the tiny configuration).
inline Statement on_every_run(std::string label, std::string reference, CheckKind kind, RunProbeCheck f,
                              bool ensembles_too = false) {
  return {std::move(label), std::move(reference), kind, [f, ensembles_too](const SuiteContext& ctx) {
            std::vector<CheckResult> all;
            ProbeOptions p;
            p.seed = ctx.seed;
            auto apply = [&](const RunInstance& r) { append(all, f(r, paper_constants(r), p)); };
            for (const auto& r : ctx.runs) apply(r);
            if (ensembles_too)
              for (const auto& e : ctx.ensembles)
                if (!e.runs.empty()) apply(e.runs.front());
            return all;
          }};
}

/// f(e, ensemble_constants(e)) on every ensemble of the suite.
inline Statement on_ensembles(std::string label, std::string reference, CheckKind kind, EnsembleCheck f) {
  return {std::move(label), std::move(reference), kind, [f](const SuiteContext& ctx) {
            std::vector<CheckResult> all;
            for (const auto& e : ctx.ensembles) append(all, f(e, ensemble_constants(e)));
            return all;
          }};
}

}  // namespace mdnpg::proofs_checks::detail
