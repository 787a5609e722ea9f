#include "campaigns/run/plan.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"
#include "input/json_input.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"

namespace viaduct::campaigns {
namespace {

// Costs measured in bench/RESULTS.md on the 2-core reference machine, rounded up to about twice the
// measurement (the machine drifts by ±20 %, and a plan must not promise less than it takes): a
// moving-force step 10–16 ns per DOF, an interaction step 14–25 ns per (structure + vehicle) DOF
// (x86-64-v2 build, issue 8's figures); the per-case set-up (filter, store, profile) a few milliseconds.
constexpr double moving_force_s_per_dof_step = 25e-9;
constexpr double interaction_s_per_dof_step = 40e-9;
constexpr double per_case_overhead_s = 5e-3;
// The modal solver's cases are short: their cost is mostly the case's own (its peaks, metric rows per
// section, store), not the steps. Fitted (issue 41) to the CPU time of three modal runs on 2 threads —
// examples/hslm_design_check.json (1 530 cases, 7 sections, 4.64 CPU-s), its line example's bridge
// B02-Mill-road alone (1 030 cases, 3 sections, 2.15 CPU-s) and examples/line_hslm_check.json (22 bridges,
// 16 490 cases, 38.3 CPU-s) — 0.4 ns per mode, axle and step, 0.35 ms per case + 0.34 ms per section, 0.24 s
// per campaign (parse, models, judging, exports), then taken ×1.1 (a machine shared by five builds
// measured them: CPU times, not wall). The plan is then 1.13–1.23× those runs (bench/RESULTS.md); the old
// 5 ns and 5 ms per case made it 3–7× (a line's plan would have been worthless).
// Refitted after the modal case loop's issue 41 work (passage tables built once per group, the store's
// batched commits and deferred index, the solver's step): the same runs took 22.3 and 2.06 CPU-s on the
// quiet machine, where the old constants planned 42.7 and 5.36 — the modal constants ×0.45.
constexpr double modal_s_per_mode_axle_step = 0.2e-9;
constexpr double modal_case_s = 0.18e-3;
constexpr double modal_case_s_per_section = 0.17e-3;
constexpr double campaign_overhead_s = 0.27;

// Cases advanced together share the step's substitutions (issue 20). The throughput per case against one
// at a time, rounded down from the lower of bench/RESULTS.md's issue 20 figures (interaction on the seed
// model: 1.57, 2.02, 2.45, 2.65 at k = 2, 4, 8, 16; moving forces: 1.63, 2.26, 2.14, 3.42).
double block_speedup(int k) {
  if (k >= 16) return 2.6;
  if (k >= 8) return 2.1;
  if (k >= 4) return 2.0;
  if (k >= 2) return 1.5;
  return 1.0;
}

// The block size the runner would take for a group (runner.hpp blocks_for_threads: the default halved
// until at least two blocks per thread), from the group's own counts: `per_matrix` cases share a step
// matrix, `n_matrices` times over. An estimate: the runner halves over the whole campaign.
int expected_block(int block_size, int threads, std::size_t per_matrix, std::size_t n_matrices) {
  const auto blocks = [&](int k) { return n_matrices * ((per_matrix + k - 1) / static_cast<std::size_t>(k)); };
  int k = block_size < 1 ? default_block_size : block_size;
  while (block_size < 1 && k > 1 && blocks(k) < 2 * static_cast<std::size_t>(std::max(1, threads))) k = (k + 1) / 2;
  return std::max(1, std::min<int>(k, static_cast<int>(std::max<std::size_t>(1, per_matrix))));
}

std::string human_time(double s) {
  char b[64];
  if (!std::isfinite(s)) return "forever";
  if (s < 120) std::snprintf(b, sizeof b, "%.3g s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.3g min", s / 60);
  else if (s < 172800) std::snprintf(b, sizeof b, "%.3g h", s / 3600);
  else std::snprintf(b, sizeof b, "%.3g days", s / 86400);
  return b;
}

std::string human_bytes(double b) {
  char s[64];
  if (b < 1e6) std::snprintf(s, sizeof s, "%.3g kB", b / 1e3);
  else if (b < 1e9) std::snprintf(s, sizeof s, "%.3g MB", b / 1e6);
  else std::snprintf(s, sizeof s, "%.3g GB", b / 1e9);
  return s;
}

double train_length_m(const std::vector<Axle>& axles) {
  double l = 0.0;
  for (const auto& a : axles) l = std::max(l, a.offset_m);
  return l;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

double free_disk_bytes(const std::string& dir) {
  std::filesystem::path p = dir.empty() ? "." : dir;
  std::error_code ec;
  while (!p.empty() && !std::filesystem::exists(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  const auto sp = std::filesystem::space(p, ec);
  return ec ? -1.0 : static_cast<double>(sp.available);
}

// What every group's estimate shares: the FE model, the deck's cut-off, the outputs.
struct PlanContext {
  const Campaign& c;
  const StructureModel& fe;
  double run_length_m, cutoff_hz, n_sections;
  int threads, block_size;
};

// One train of a group: the cost of one of its time steps, the step and how far and long it runs, the
// history columns it keeps; the group's DOFs (modes for a modal group) and expected block size.
struct TrainCost {
  double per_step_s = 0.0, dt_s = 0.0, distance_m = 0.0, free_vibration_s = 0.0, columns = 0.0;
  int dofs = 0, block = 1;
};

// The modes a modal group's run keeps, by the run's own rule (cases/cases.cpp prepare_group: the modal basis
// of the group's bridge variant with its cut-off or n_modes); the default basis's count is known from the
// parse (Campaign::variant_en_modes). Issue 38: an estimate from n_k = k²·n0 counted one mode more.
double modes_the_run_keeps(const Campaign& c, const TrainGroup& g) {
  const std::size_t v = static_cast<std::size_t>(g.variant);
  if (!g.modal.cutoff_hz && !g.modal.n_modes && v < c.variant_en_modes.size()) return c.variant_en_modes[v];
  eurocode::ModalBasisOptions bo;
  bo.cutoff_hz = g.modal.cutoff_hz;
  bo.n_modes = g.modal.n_modes;
  bo.damping_ratio = g.modal.damping_ratio;
  bo.deck_damping_ratios = g.modal.deck_damping_ratios;
  return eurocode::build_deck_modal_basis(StructureModel::build(modal_track_bridge(c, g.variant, g.loaded_track), std::nullopt),
                                          bo)
      .n_modes();
}

TrainCost train_cost(const PlanContext& x, const TrainGroup& g, const std::vector<Axle>& axles, int vehicle_dofs,
                     std::size_t n_band_cases, std::size_t group_cases, double group_modes) {
  const Campaign& c = x.c;
  TrainCost tc;
  const double len = train_length_m(axles);
  tc.columns = 1.0 + 4.0 * x.n_sections;
  if (g.solver == GroupSolver::modal) {
    // The group's own bridge variant (a lower n0 keeps more modes up to the same cut-off).
    const std::size_t v = static_cast<std::size_t>(g.variant);
    const double cutoff_v = c.outputs.acceleration_cutoff_hz > 0 || c.variant_n3_hz.size() <= v
                                ? x.cutoff_hz
                                : en_acceleration_cutoff_hz(c, static_cast<int>(v));
    const double f_top = g.modal.cutoff_hz ? *g.modal.cutoff_hz : cutoff_v;
    const double modes = group_modes;
    tc.dofs = static_cast<int>(modes);
    tc.dt_s = 1.0 / (g.modal.steps_per_period * f_top);
    tc.per_step_s = modal_s_per_mode_axle_step * modes * (static_cast<double>(axles.size()) + x.n_sections);
    tc.distance_m = c.bridge.length_m() + len;
    tc.free_vibration_s = std::max(g.modal.free_vibration_s, free_vibration_floor_s(c, g.variant));
    tc.columns = 0.0;  // the modal solver keeps running peaks only
    return tc;
  }
  const bool ia = g.solver == GroupSolver::interaction;
  // An automatic interaction step is per speed (Campaign::interaction_step_m): the highest speed's, the finest.
  const SolverSettings s =
      case_solver(c, g, g.speeds_m_per_s.empty() ? 0.0 : *std::max_element(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end()));
  tc.dofs = x.fe.n_dofs() + (ia ? vehicle_dofs : 0);
  tc.dt_s = s.dt_s;
  // Interaction cases share a step matrix per train and speed (the rail differs); moving-force cases
  // one per group (runner.hpp blockable).
  tc.block = ia ? expected_block(x.block_size, x.threads, n_band_cases, g.trains.size() * g.speeds_m_per_s.size())
                : expected_block(x.block_size, x.threads, group_cases, 1);
  tc.per_step_s = (ia ? interaction_s_per_dof_step : moving_force_s_per_dof_step) * tc.dofs / block_speedup(tc.block);
  tc.distance_m = x.run_length_m + len;
  tc.free_vibration_s = std::max(s.free_vibration_s, free_vibration_floor_s(c, g.variant));
  if (ia) tc.columns += 2.0 * static_cast<double>(c.outputs.wheels.size());
  return tc;
}

// What the estimate refuses (impossible: it cannot run here) or questions (absurd: --force runs it).
void check_plan_limits(CampaignPlan& p, const Campaign& c, const std::string& output_dir) {
  if (p.n_cases > static_cast<std::size_t>(INT_MAX))
    p.impossible.push_back("found " + std::to_string(p.n_cases) + " cases, expected at most " + std::to_string(INT_MAX) +
                           " (the case index is a 32-bit integer)");
  if (p.max_steps > plan_max_steps_per_case)
    p.impossible.push_back("found a case of " + format_number(p.max_steps) +
                           " time steps (the lowest speed, dt_s, free_vibration_s), expected at most " +
                           format_number(plan_max_steps_per_case));
  const double ram = physical_memory_bytes();
  if (ram > 0 && p.memory_bytes > ram)
    p.impossible.push_back("found an estimated " + human_bytes(p.memory_bytes) + " of memory, expected at most the machine's " +
                           human_bytes(ram));
  if (p.n_cases > static_cast<std::size_t>(c.max_cases))
    p.absurd.push_back("found " + std::to_string(p.n_cases) +
                       " cases, expected at most max_cases = " + std::to_string(c.max_cases));
  if (p.wall_s > plan_max_wall_hours * 3600.0)
    p.absurd.push_back("found an estimated " + human_time(p.wall_s) + " on " + std::to_string(p.threads) +
                       " thread(s), expected at most " + format_number(plan_max_wall_hours) + " h");
  if (!output_dir.empty()) {
    const double free = free_disk_bytes(output_dir);
    if (free >= 0 && p.disk_bytes > free)
      p.absurd.push_back("found an estimated " + human_bytes(p.disk_bytes) + " of results, expected at most the " +
                         human_bytes(free) + " free in " + output_dir);
  }
}

}  // namespace

CampaignPlan plan_campaign(const Campaign& c, int threads, const std::string& output_dir, int block_size) {
  CampaignPlan p;
  p.n_cases = count_cases(c);
  p.threads = threads > 0 ? threads : omp_get_max_threads();
  const StructureModel fe = StructureModel::build(c.bridge, c.track);
  const PlanContext x{c,
                      fe,
                      fe.running_beam().x_end() - fe.running_beam().x_begin(),
                      c.outputs.acceleration_cutoff_hz > 0 ? c.outputs.acceleration_cutoff_hz : en_acceleration_cutoff_hz(c, 0),
                      static_cast<double>(c.outputs.sections_m.size()),
                      p.threads,
                      block_size};
  double metrics_per_case = 0.0, history_bytes_per_thread = 0.0, kept_history_bytes = 0.0;
  for (const auto& g : c.groups) {
    GroupPlan gp;
    gp.name = g.name;
    gp.solver = to_string(g.solver);
    std::size_t n_band_cases = 0;
    for (int b : group_band_sets(c, g))
      n_band_cases += (b < 0 || c.irregularities.band_sets[b].smooth || g.realisation >= 0)  // a joined run: one rail
                          ? 1
                          : static_cast<std::size_t>(c.irregularities.realisations);
    gp.cases = g.trains.size() * g.speeds_m_per_s.size() * n_band_cases;
    const double v_min = g.speeds_m_per_s.empty() ? 1.0 : g.speeds_m_per_s.front();
    double steps_sum_per_speed = 0.0;  // Σ over speeds of 1/v, for the total
    for (double v : g.speeds_m_per_s) steps_sum_per_speed += 1.0 / v;
    const double modes = g.solver == GroupSolver::modal ? modes_the_run_keeps(c, g) : 0.0;  // once per group
    for (const auto& t : g.trains) {
      std::vector<Axle> axles = t.axles;
      int vehicle_dofs = 0;
      if (t.multibody) {
        const TrainModel mb = TrainModel::build(*t.multibody);
        if (axles.empty()) axles = mb.static_axle_loads();
        vehicle_dofs = mb.n_dofs();
      }
      const TrainCost tc = train_cost(x, g, axles, vehicle_dofs, n_band_cases, gp.cases, modes);
      gp.dofs = tc.dofs;
      if (g.solver != GroupSolver::modal) gp.block = tc.block;
      const double steps_max = (tc.distance_m / v_min + tc.free_vibration_s) / tc.dt_s;
      gp.max_steps = std::max(gp.max_steps, steps_max);
      const double steps_total = (tc.distance_m * steps_sum_per_speed + tc.free_vibration_s * g.speeds_m_per_s.size()) / tc.dt_s;
      const double case_s =
          g.solver == GroupSolver::modal ? modal_case_s + modal_case_s_per_section * x.n_sections : per_case_overhead_s;
      gp.cpu_s += (steps_total * tc.per_step_s + case_s * g.speeds_m_per_s.size()) * n_band_cases;
      history_bytes_per_thread = std::max(history_bytes_per_thread, steps_max * tc.columns * 8.0 * 2.0);  // history + filter copy
      if (c.outputs.keep_histories && g.solver != GroupSolver::modal)
        kept_history_bytes += (steps_total * n_band_cases) * tc.columns * 20.0;  // CSV text, 17 digits
      metrics_per_case =
          std::max(metrics_per_case, 4.0 * x.n_sections + (t.multibody ? 2.0 * t.multibody->vehicles.size() : 0.0) +
                                         2.0 * static_cast<double>(c.outputs.wheels.size()) + 1.0);
    }
    p.cpu_s += gp.cpu_s;
    p.max_steps = std::max(p.max_steps, gp.max_steps);
    p.groups.push_back(gp);
  }
  const double workers = static_cast<double>(std::max<std::size_t>(1, std::min<std::size_t>(p.n_cases, p.threads)));
  p.wall_s = p.cpu_s / workers + campaign_overhead_s;  // the campaign's own work is serial
  p.cpu_s += campaign_overhead_s;
  const double n = static_cast<double>(p.n_cases);
  // Memory: the shared FE model (sparse matrices and factors, ~1 kB per DOF), each thread's state and
  // history, the case list, and at the end every row, cases.csv and summary.json in memory at once.
  const double row_bytes = 160.0 + metrics_per_case * 48.0;
  // Every bridge variant (bounds, uncertain runs) holds its own FE model and modal bridge (prepare()):
  // about 250 B per DOF measured (1024 runs of 1232 DOFs: 317 MB), taken twice.
  const double variant_models = static_cast<double>(c.variants.size() - 1) * fe.n_dofs() * 512.0;
  p.memory_bytes = 64e6 /* program, libraries, modal bases */ + fe.n_dofs() * 1024.0 + variant_models +
                   p.threads * (history_bytes_per_thread + fe.n_dofs() * 1024.0) + n * 200.0 /* cases */ +
                   n * row_bytes /* rows */ + n * metrics_per_case * 26.0 /* cases.csv */ +
                   n / std::max(1, c.irregularities.realisations) * metrics_per_case * 600.0 /* summary cells */;
  p.disk_bytes = n * (150.0 + metrics_per_case * 30.0) /* sqlite */ + n * metrics_per_case * 26.0 /* csv */ +
                 n / std::max(1, c.irregularities.realisations) * metrics_per_case * 250.0 /* summary */ + kept_history_bytes;
  check_plan_limits(p, c, output_dir);
  return p;
}

void refuse_absurd_plan(const CampaignPlan& p, bool force) {
  if (!p.impossible.empty()) throw InputError("", p.impossible.front() + " (viaduct plan; not even with --force)");
  if (!p.absurd.empty() && !force)
    throw InputError("", p.absurd.front() + " (viaduct plan; reduce the campaign or pass --force)");
}

nlohmann::json CampaignPlan::to_json() const {
  nlohmann::json j = {{"schema", "viaduct-plan/1"},
                      {"n_cases", n_cases},
                      {"threads", threads},
                      {"cpu_time_s", cpu_s},
                      {"wall_time_s", wall_s},
                      {"memory_bytes", memory_bytes},
                      {"disk_bytes", disk_bytes},
                      {"max_steps_per_case", max_steps},
                      {"refused_without_force", absurd},
                      {"refused", impossible},
                      {"groups", nlohmann::json::array()}};
  for (const auto& g : groups)
    j["groups"].push_back({{"name", g.name},
                           {"solver", g.solver},
                           {"cases", g.cases},
                           {"dofs", g.dofs},
                           {"max_steps_per_case", g.max_steps},
                           {"cpu_time_s", g.cpu_s},
                           {"block", g.block}});
  return j;
}

std::string plan_text(const Campaign& c, const CampaignPlan& p) {
  std::string s = c.name + ": " + std::to_string(p.n_cases) + " cases (max_cases " + std::to_string(c.max_cases) + ")\n";
  char line[256];
  auto print = [&](const GroupPlan& g, const std::string& extra) {
    std::snprintf(line, sizeof line, "  %-20s %-14s %9zu cases  %7d %s  %10.3g steps/case max  %s CPU", g.name.c_str(),
                  g.solver.c_str(), g.cases, g.dofs, g.solver == "modal" ? "modes" : "DOFs ", g.max_steps,
                  human_time(g.cpu_s).c_str());
    s += line;
    s += g.block > 1 ? "  (blocks of " + std::to_string(g.block) + ")" : "";
    s += extra + "\n";
  };
  // An uncertain study's runs (campaigns/file/uncertain.hpp): one line per group over all its runs.
  std::vector<GroupPlan> runs;
  std::vector<std::size_t> n_runs;
  for (std::size_t i = 0; i < p.groups.size(); ++i) {
    const GroupPlan& g = p.groups[i];
    const TrainGroup* cg = i < c.groups.size() && c.groups[i].name == g.name ? &c.groups[i] : nullptr;
    if (!cg || cg->run < 0) {
      print(g, "");
      continue;
    }
    std::size_t k = 0;
    while (k < runs.size() && runs[k].name != cg->base_name + "@u*") ++k;
    if (k == runs.size()) {
      runs.push_back(g);
      runs.back().name = cg->base_name + "@u*";
      runs.back().cases = 0;
      runs.back().cpu_s = 0.0;
      runs.back().max_steps = 0.0;
      n_runs.push_back(0);
    }
    runs[k].cases += g.cases;
    runs[k].cpu_s += g.cpu_s;
    runs[k].max_steps = std::max(runs[k].max_steps, g.max_steps);
    ++n_runs[k];
  }
  for (std::size_t k = 0; k < runs.size(); ++k) print(runs[k], "  (" + std::to_string(n_runs[k]) + " uncertain runs)");
  s += "  estimated: " + human_time(p.wall_s) + " on " + std::to_string(p.threads) + " thread(s) (" + human_time(p.cpu_s) +
       " CPU), " + human_bytes(p.memory_bytes) + " of memory, " + human_bytes(p.disk_bytes) + " on disk\n";
  s += "  (order of magnitude from bench/RESULTS.md's costs per DOF and step)\n";
  for (const auto& r : p.impossible) s += "  viaduct run refuses it: " + r + "\n";
  for (const auto& r : p.absurd) s += "  viaduct run refuses it without --force: " + r + "\n";
  if (p.impossible.empty() && p.absurd.empty()) s += "  viaduct run would start it\n";
  return s;
}

void LinePlan::add(const std::string& bridge, CampaignPlan plan) {
  n_cases += plan.n_cases;
  threads = plan.threads;
  cpu_s += plan.cpu_s;
  wall_s += plan.wall_s;
  disk_bytes += plan.disk_bytes;
  memory_bytes = std::max(memory_bytes, plan.memory_bytes);
  bridges.emplace_back(bridge, std::move(plan));
}

nlohmann::json LinePlan::to_json() const {
  nlohmann::json j = {{"schema", "viaduct-line-plan/1"},
                      {"name", name},
                      {"n_bridges", bridges.size()},
                      {"n_cases", n_cases},
                      {"threads", threads},
                      {"cpu_time_s", cpu_s},
                      {"wall_time_s", wall_s},
                      {"memory_bytes", memory_bytes},
                      {"disk_bytes", disk_bytes},
                      {"bridges", nlohmann::json::array()}};
  for (const auto& [name, p] : bridges) {
    nlohmann::json b = p.to_json();
    b.erase("schema");
    b["name"] = name;
    j["bridges"].push_back(b);
  }
  return j;
}

std::string line_plan_text(const LinePlan& p) {
  std::string s = p.name + ": a line of " + std::to_string(p.bridges.size()) + " bridges, " + std::to_string(p.n_cases) +
                  " cases, run one bridge after another\n";
  double longest = 0.0;
  for (const auto& b : p.bridges) longest = std::max(longest, b.second.wall_s);
  char line[256];
  for (const auto& [name, b] : p.bridges) {
    std::snprintf(line, sizeof line, "  %-24s %9zu cases  %10s on %d thread(s)  %s CPU%s\n", name.c_str(), b.n_cases,
                  human_time(b.wall_s).c_str(), b.threads, human_time(b.cpu_s).c_str(),
                  b.wall_s == longest && p.bridges.size() > 1 ? "  (the longest)" : "");
    s += line;
    for (const std::string& a : b.absurd) s += "    refused without --force: " + a + "\n";
    for (const std::string& a : b.impossible) s += "    refused: " + a + "\n";
  }
  s += "  estimated: " + human_time(p.wall_s) + " on " + std::to_string(p.threads) + " thread(s) (" + human_time(p.cpu_s) +
       " CPU), " + human_bytes(p.memory_bytes) + " of memory, " + human_bytes(p.disk_bytes) + " on disk\n";
  s += "  (order of magnitude from bench/RESULTS.md's costs per DOF and step)\n";
  return s;
}

}  // namespace viaduct::campaigns
