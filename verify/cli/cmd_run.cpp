// mdnpg run: MDNPG (Algorithm `alg: moentum pg`) or a baseline, any method of the method
// registry (mdnpg/core/methods.hpp), on a built-in multi-agent model and a communication graph,
// recording per iteration the quantities of the records of NOTATION.md (summary level), every
// gradient exact. The pieces: run_parts.hpp.
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "command.hpp"
#include "mpi_backend.hpp"
#include "mdnpg/core/trace.hpp"
#include "mdnpg/tabular/error.hpp"
#include "parse.hpp"
#include "run_parts.hpp"
#include "spec.hpp"

namespace mdnpg::cli {
using json = nlohmann::json;
namespace {

core::TraceLevel trace_level(const std::string& name) {
  return name == "exact"  ? core::TraceLevel::Exact
         : name == "full" ? core::TraceLevel::Full
                          : core::TraceLevel::Summary;
}

int run_command(const std::vector<std::string>& given_args, std::ostream& out, std::ostream& err) {
  const auto args = expand_spec("run", given_args);  // --spec FILE: the recorded arguments (spec.hpp)
  RunOptions o;
  CLI::App app{
      "mdnpg run: Algorithm 1 (MDNPG) or a baseline with the real stochastic estimators on exact models.\n"
      "Every gradient in the records is exact (tabular/)."};
  add_run_options(app, o);
  std::string spec_file;
  app.add_option("--spec", spec_file,
                 "rerun a spec or a results file (its \"spec\"): same arguments, inputs checked by SHA-256; "
                 "only output flags beside it");
  if (!parse_or_help(app, args, out)) return kExitOk;
  o.spec = make_spec("run", args);
  const auto& entry = run_method_entry(o);
  if (!app.count("--momentum") && (o.env == "gridworld" || o.env == "gridworld-unit"))
    o.method["momentum"] = 0.6;  // fig. singleagent1
  const auto models = build_models(app, o);
  const RunGraph g = build_graph(app, o, models.num_agents());
  const int n = static_cast<int>(g.W.rows());
  const auto method = configure_run(app, o, entry);  // every option the method uses, validated once
  if (!entry.exact_detail && o.trace_level == "exact")
    throw InvalidInput("options", "--trace-level", "", "exact",
                       "summary or full for " + o.algorithm + " (exact is for the MDNPG loop)");
  // The paper's output rule: theta_out = theta_i^t with (i, t) uniform, drawn before the run.
  // Centralized methods keep one iterate (n = 1 semantics): the rule draws over t only.
  const auto output_index =
      core::draw_output_index(entry.centralized ? 1 : n, method.common().iterations, o.common.seed);
  const auto& procs = processes();
  if (procs.size() > 1 && !entry.distributes())
    throw InvalidInput("mpirun", "processes", "", std::to_string(procs.size()),
                       "1 for " + o.algorithm + " (a centralized or single-agent method has no agents to spread)");
  if (procs.size() > 1 && !o.trace.empty() && trace_level(o.trace_level) != core::TraceLevel::Summary)
    throw InvalidInput("options", "--trace-level", "", o.trace_level,
                       "summary under mpirun (full and exact write every agent's trajectories and exact detail, "
                       "which live in the process owning the agent)");
  const json cfg = run_config(o, g, models.horizon(), output_index, procs.size());
  const auto comm_ptr = make_communicator(g.W);
  const core::Communicator& comm = *comm_ptr;
  core::RunControl ctl;
  if (o.exact_every < 0)
    throw InvalidInput("options", "--exact-every", "", std::to_string(o.exact_every),
                       ">= 0 (0: no exact records; K: at t = 0, K, 2K, ..., T)");
  ctl.exact_every = o.exact_every;
  const bool tty = ::isatty(2) != 0;
  if (tty)
    ctl.progress = [&err](int t, int T) {
      if (t % 10 == 0 || t == T) err << "\rmdnpg run: iteration " << t << " / " << T << std::flush;
    };
  // The trace file is created at the first finished iteration, so that options the algorithms
  // reject before iterating leave no file behind (an interrupted run keeps what it finished).
  const auto level = trace_level(o.trace_level);
  const auto make_trace = [&] {
    return std::make_unique<core::TraceWriter>(o.trace, cfg, level, models.parametrization->num_params(), n,
                                               models.horizon(), o.common.batch_size);
  };
  std::unique_ptr<core::TraceWriter> trace;
  ctl.exact_detail = !o.trace.empty() && level == core::TraceLevel::Exact;
  if (ctl.exact_detail && o.exact_every != 1)
    throw InvalidInput("options", "--exact-every", "", std::to_string(o.exact_every),
                       "1 with --trace-level exact (its exact detail is per iteration)");
  std::vector<double> theta_out;
  const bool root = procs.rank() == 0;  // the one process that writes
  ctl.on_iteration = [&](const core::IterationRecord& r, const core::IterationState& st) {
    if (!o.trace.empty() && root) {
      if (!trace) trace = make_trace();
      trace->append(r, &st);
    }
    const auto [oi, ot] = output_index;
    if (r.t == ot && oi < st.theta.cols())
      theta_out.assign(st.theta.col(oi).data(), st.theta.col(oi).data() + st.theta.rows());
  };
  const auto res = method.run(models, comm, core::initial_parameters(models), ctl);
  if (tty) err << "\n";
  if (!o.trace.empty() && !trace && root)
    trace = make_trace();  // a run with no iteration still leaves a (complete, empty) trace
  if (trace) trace->finish(res.status);
  // Everything computed: now write.
  if (root) write_run_outputs(o, cfg, res, models, theta_out, output_index, out);
  if (res.status.diverged) {
    err << "mdnpg run: " << res.status.text() << " ("
        << (res.status.iteration == 0 ? std::string("no record")
                                      : "the records of t = 0.." + std::to_string(res.status.iteration - 1))
        << " written, with \"status\")\n";
    return kExitDiverged;
  }
  return kExitOk;
}

}  // namespace

Command make_run_command() {
  Command c;
  c.name = "run";
  c.summary = "run MDNPG or a baseline on a multi-agent model and record the proof quantities per iteration";
  c.run = run_command;
  c.distributes = true;
  return c;
}

}  // namespace mdnpg::cli
