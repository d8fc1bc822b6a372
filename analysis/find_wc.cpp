#include "analysis/find_wc.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "analysis/run_pool.h"
#include "analysis/study_folder.h"
#include "analysis/sweep_plan.h"
#include "sim/scene/scene.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

constexpr double kFirstHorizonPeriods = 400; // the bracket's horizon, in wave periods
// The horizon grows by doubling up to this: 1600 periods (t = 8768 at ε̇ = 0.183, the length of
// the committed grid runs, docs/reproduce/). ⟨τ⟩ beyond a third of it is not timed: w_c is the
// divergence of the τ that runs of this length can measure.
constexpr double kLongestHorizonPeriods = 1600;
constexpr int kProbeRuns = 2; // runs per probe while bracketing
constexpr int kProbesPerRound = 4;
constexpr int kRounds = 40; // refinement steps at most (each runs one batch)

std::string number(const char* pattern, double v) {
  return report_number(pattern, v);
}
std::string g(double v) {
  return number("%.6g", v);
}

double cpu_seconds_now() {
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  auto s = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return s(self.ru_utime) + s(self.ru_stime) + s(children.ru_utime) + s(children.ru_stime);
}

// The settings that make a search what it is, one "key = value" a line (DIR/find-wc.txt).
std::vector<std::pair<std::string, std::string>> settings(const FindWcOptions& o,
                                                          const std::string& scene_text) {
  std::vector<std::pair<std::string, std::string>> s = {
      {"format", "perigran-find-wc 1"},
      {"scene", o.scene_path},
      {"scene text (FNV-1a)", fnv1a_hex(scene_text)},
      {"precision", g(o.precision)},
      {"runs per width", std::to_string(o.runs_per_width)},
      {"max runs", std::to_string(o.max_runs)}};
  std::string sets;
  for (const auto& x : o.overrides)
    sets += (sets.empty() ? "" : " ") + x;
  s.push_back({"--set", sets.empty() ? "(none)" : sets});
  return s;
}

struct WidthState {
  double w = 0;
  std::int64_t steps = 0;
  int runs = 0;
  bool have = false; // summarized at (steps, runs)
  bool lost = false; // every run stopped by a guard
  std::string lost_reason;
  EnsembleSummary summary;
  WidthRuns outcome;
  int found = 0, startup = 0;
  std::vector<double> taus;
};

// Every run had its transition (or 3/4 did, the others start-up jams: analyze's rule), and the
// horizon is at least 3 × ⟨τ⟩ (shorter, and the runs that would have jammed later are missing).
bool timed(const WidthState& x) {
  const int M = x.outcome.runs;
  if (M == 0) return false;
  return x.found == M || (4 * x.found >= 3 * M && x.found + x.startup == M);
}
bool long_enough(const WidthState& x) {
  return 3 * mean_of(x.taus) <= x.outcome.horizon;
}
bool eligible(const WidthState& x) {
  return timed(x) && long_enough(x);
}
bool startup_dominated(const WidthState& x) {
  return x.outcome.runs > 0 && 2 * x.startup >= x.outcome.runs;
}
bool mixed(const WidthState& x) {
  return x.outcome.jammed > 0 && x.outcome.jammed < x.outcome.runs;
}

class Search {
public:
  Search(const FindWcOptions& o, const Scene& scene, FindWcResult& r)
      : o_(o), scene_(scene), r_(r) {
    quantum_ = std::min(0.005, o.precision / 2);
    steps_per_period_ = scene.derived.period / scene.run.dt;
    first_steps_ = horizon_steps(kFirstHorizonPeriods);
    longest_steps_ = horizon_steps(kLongestHorizonPeriods);
    two_a_ = 2 * scene.tube.a;
  }

  void run();

private:
  const FindWcOptions& o_;
  const Scene& scene_;
  FindWcResult& r_;
  double quantum_ = 0.0025, steps_per_period_ = 100, two_a_ = 3;
  std::int64_t first_steps_ = 0, longest_steps_ = 0;
  std::map<long long, WidthState> widths_;
  int spent_ = 0; // runs asked for so far (every horizon of every width)

  std::int64_t horizon_steps(double periods) const {
    return static_cast<std::int64_t>(std::ceil(periods * steps_per_period_));
  }
  long long key(double w) const { return std::llround(w / quantum_); }
  double snap(double w) const { return key(w) * quantum_; }
  std::string width_dir(double w, std::int64_t steps) const {
    char name[64];
    std::snprintf(name, sizeof name, "w%.4f/h%08lld", w, static_cast<long long>(steps));
    return (fs::path(o_.out_dir) / name).string();
  }
  std::string run_dir(double w, std::int64_t steps, int k) const {
    char name[16];
    std::snprintf(name, sizeof name, "run-%03d", k);
    return (fs::path(width_dir(w, steps)) / name).string();
  }
  void decide(const std::string& text) {
    r_.decisions.push_back(text);
    if (o_.say) o_.say(text);
  }

  // A request: width w at `steps` with `runs` runs. Returns false when the budget is spent.
  struct Want {
    double w;
    std::int64_t steps;
    int runs;
  };
  bool run_batch(const std::vector<Want>& wants);
  void summarize(WidthState& x);
  std::vector<WidthRuns> outcomes() const;
  bool fit(std::vector<double>& ws, std::vector<std::vector<double>>& taus);
  double predicted(double w) const;
  double width_share(std::size_t i, const std::vector<double>& ws,
                     const std::vector<std::vector<double>>& taus) const;
  void finish();
};

bool Search::run_batch(const std::vector<Want>& wants) {
  std::vector<RunJob> jobs;
  std::vector<Want> accepted;
  for (const auto& want : wants) {
    const double w = snap(want.w);
    WidthState& x = widths_[key(w)];
    if (x.have && x.steps == want.steps && x.runs >= want.runs) continue;
    const int already = x.steps == want.steps ? x.runs : 0;
    if (spent_ + want.runs - already > o_.max_runs) {
      decide("budget: " + std::to_string(o_.max_runs) + " runs (--max-runs) would be exceeded by " +
             std::to_string(want.runs - already) + " runs at w = " + g(w) + "; stopping here");
      return false;
    }
    spent_ += want.runs - already;
    for (int k = 0; k < want.runs; ++k) {
      RunJob job;
      job.scene_path = o_.scene_path;
      job.overrides = {"output.frame_every=0", "output.frames_per_period=0",
                       "output.fields_every=0"};
      job.overrides.insert(job.overrides.end(), o_.overrides.begin(), o_.overrides.end());
      job.overrides.push_back("run.stop_when=jammed");
      job.overrides.push_back("control.w=" + number("%.4f", w));
      job.overrides.push_back("run.steps=" + std::to_string(want.steps));
      job.overrides.push_back("run.seed=" + std::to_string(scene_.run.seed + k));
      job.directory = run_dir(w, want.steps, k);
      job.guard_stop_excludes = true;
      if (run_finished(job.directory))
        ++r_.runs_reused;
      else
        ++r_.runs_run;
      jobs.push_back(std::move(job));
    }
    x.w = w, x.steps = want.steps, x.runs = want.runs, x.have = false;
    accepted.push_back({w, want.steps, want.runs});
  }
  if (jobs.empty()) return true;
  int failures = run_jobs(o_.executable, jobs, o_.jobs, [&](std::size_t i, int status) {
    if (!exit_counts_as_done(jobs[i], status))
      decide("run " + jobs[i].directory + " " + describe_exit(jobs[i], status));
  });
  if (interrupted()) throw std::runtime_error("interrupted; run the same command again to resume");
  if (failures)
    throw std::runtime_error(std::to_string(failures) +
                             " runs failed (their run.log says why); run the same command again "
                             "to retry them");
  for (const auto& want : accepted)
    summarize(widths_[key(want.w)]);
  return true;
}

void Search::summarize(WidthState& x) {
  std::vector<std::string> dirs;
  for (int k = 0; k < x.runs; ++k)
    dirs.push_back(run_dir(x.w, x.steps, k));
  x.have = true;
  try {
    x.summary = summarize_run_folders(dirs);
  } catch (const std::exception& e) {
    x.lost = true;
    x.lost_reason = e.what();
    x.outcome = WidthRuns{x.w, 0, 0, 0};
    decide("w = " + g(x.w) + ": no run to count (" + e.what() + ")");
    return;
  }
  x.outcome = WidthRuns{};
  x.outcome.w = x.w;
  x.outcome.runs = static_cast<int>(x.summary.runs.size());
  x.found = x.startup = 0;
  x.taus.clear();
  for (const auto& run : x.summary.runs) {
    const auto status = run.transition.status;
    x.outcome.jammed += status == TransitionStatus::found || status == TransitionStatus::startup ||
                        std::isfinite(run.t_stop);
    x.found += status == TransitionStatus::found;
    x.startup += status == TransitionStatus::startup;
    if (run.transition.found) x.taus.push_back(run.transition.tau);
  }
  x.outcome.horizon = x.steps * scene_.run.dt;
  if (!x.summary.excluded.empty())
    r_.notes.push_back("w = " + g(x.w) + ": " + std::to_string(x.summary.excluded.size()) +
                       " runs stopped by a guard, left out of its counts");
}

std::vector<WidthRuns> Search::outcomes() const {
  std::vector<WidthRuns> out;
  for (const auto& [k, x] : widths_)
    if (x.have && !x.lost) out.push_back(x.outcome);
  return out;
}

// The τ-divergence fit over the eligible widths, with analyze's rule for which fit is quoted.
bool Search::fit(std::vector<double>& ws, std::vector<std::vector<double>>& taus) {
  ws.clear(), taus.clear();
  for (const auto& [k, x] : widths_)
    if (x.have && !x.lost && eligible(x)) ws.push_back(x.w), taus.push_back(x.taus);
  r_.fit = fit_tau_divergence(ws, taus, 200, 1, two_a_);
  r_.w_c_source.clear();
  if (r_.fit.ok && !r_.fit.w_c_at_bound)
    r_.w_c = r_.fit.w_c, r_.w_c_error = r_.fit.w_c_error, r_.w_c_source = "free α";
  else if (r_.fit.ok_alpha1)
    r_.w_c = r_.fit.w_c_alpha1, r_.w_c_error = r_.fit.w_c_alpha1_error, r_.w_c_source = "α = 1";
  return !r_.w_c_source.empty();
}

double Search::predicted(double w) const {
  if (!(w < r_.w_c)) return HUGE_VAL;
  if (r_.w_c_source == "free α") return r_.fit.amplitude * std::pow(r_.w_c - w, -r_.fit.alpha);
  return r_.fit.amplitude_alpha1 / (r_.w_c - w);
}

// How much width i's runs alone move the α = 1 w_c: the standard deviation of w_c over 100
// resamples of that width's runs with the others held (seeded). More seeds go where it is largest.
double Search::width_share(std::size_t i, const std::vector<double>& ws,
                           const std::vector<std::vector<double>>& taus) const {
  std::mt19937_64 rng(7 + i);
  std::vector<double> values;
  for (int b = 0; b < 100; ++b) {
    std::vector<std::vector<double>> t = taus;
    std::uniform_int_distribution<std::size_t> pick(0, taus[i].size() - 1);
    for (auto& v : t[i])
      v = taus[i][pick(rng)];
    const DivergenceFit f = fit_tau_divergence(ws, t, 0, 1, two_a_);
    if (f.ok_alpha1) values.push_back(f.w_c_alpha1);
  }
  if (values.size() < 2) return 0;
  double m = 0, ss = 0;
  for (double v : values)
    m += v;
  m /= values.size();
  for (double v : values)
    ss += (v - m) * (v - m);
  return std::sqrt(ss / (values.size() - 1));
}

void Search::run() {
  const int M = o_.runs_per_width;
  // 1. The bracket, at the first horizon, 2 runs a probe.
  double lo = 0.5 * two_a_, hi = two_a_;
  decide("bracket: probes of " + std::to_string(kProbeRuns) +
         " runs to t = " + g(first_steps_ * scene_.run.dt) + " (" + g(kFirstHorizonPeriods) +
         " wave periods) in [" + g(lo) + ", " + g(hi) + ")");
  for (double floor : {0.5, 0.25}) {
    lo = snap(floor * two_a_);
    if (!run_batch({{lo, first_steps_, kProbeRuns}})) return finish();
    const WidthState& x = widths_[key(lo)];
    if (x.have && x.outcome.runs > 0 && x.outcome.jammed == x.outcome.runs) break;
    if (floor == 0.25) {
      r_.why_not =
          x.lost
              ? "no run to count: every run at w = " + g(lo) + " (a quarter of the straight " +
                    "tube's " + g(two_a_) + ") was stopped by a guard (" + x.lost_reason + ")"
              : "no width jams: even at w = " + g(lo) + " (a quarter of the straight tube's " +
                    g(two_a_) + ") not every run jammed by t = " + g(first_steps_ * scene_.run.dt);
      return finish();
    }
    r_.notes.push_back("the search range's lower end w = " + g(lo) +
                       " (half the straight tube's width) did not jam in both probe runs; lowered "
                       "it to a quarter");
    decide(r_.notes.back());
  }
  const double bracket_tol = std::max(0.04, 4 * o_.precision);
  while (hi - lo > bracket_tol) {
    std::vector<Want> probes;
    for (int k = 1; k <= kProbesPerRound; ++k) {
      const double w = snap(lo + (hi - lo) * k / (kProbesPerRound + 1));
      if (w > lo && w < hi) probes.push_back({w, first_steps_, kProbeRuns});
    }
    if (probes.empty()) break;
    if (!run_batch(probes)) return finish();
    double new_lo = lo, new_hi = hi;
    for (const auto& [k, x] : widths_) {
      if (!x.have || x.lost || x.w < lo || x.w > hi) continue;
      if (x.outcome.jammed == 0) new_hi = std::min(new_hi, x.w);
    }
    for (const auto& [k, x] : widths_)
      if (x.have && !x.lost && x.w < new_hi && x.outcome.jammed == x.outcome.runs)
        new_lo = std::max(new_lo, x.w);
    decide("bracket at t = " + g(first_steps_ * scene_.run.dt) +
           ": every probe run jammed at w = " + g(new_lo) + ", none at w = " + g(new_hi));
    if (new_lo == lo && new_hi == hi) break;
    lo = new_lo, hi = new_hi;
  }
  // 2. The window where τ is measurable: widths below hi, M runs each, until the runs jam during
  // their start-up.
  const double step = std::max(quantum_, snap(2.5 * o_.precision));
  decide("window: widths every " + g(step) + " below w = " + g(hi) + ", " + std::to_string(M) +
         " runs each, down to the first whose runs jam in their start-up");
  double next = hi - step, floor_w = lo;
  for (int n = 0; n < 12 && next > 0.25 * two_a_; n += 2) {
    std::vector<Want> batch = {{next, first_steps_, M}, {next - step, first_steps_, M}};
    if (!run_batch(batch)) return finish();
    bool bottom = false;
    for (const auto& want : batch) {
      const WidthState& x = widths_[key(snap(want.w))];
      if (x.have && !x.lost && startup_dominated(x))
        bottom = true, floor_w = std::max(floor_w, x.w);
    }
    next -= 2 * step;
    if (bottom) break;
  }
  // 3. Refine.
  std::vector<double> ws;
  std::vector<std::vector<double>> taus;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<Want> wants;
    // Mixed outcomes: the horizon must grow there (or the width stays out of the fit).
    for (const auto& [k, x] : widths_)
      if (x.have && !x.lost && ((mixed(x) && !timed(x)) || (timed(x) && !long_enough(x))) &&
          x.steps < longest_steps_) {
        const std::int64_t steps = std::min(2 * x.steps, longest_steps_);
        wants.push_back({x.w, steps, std::max(x.runs, kProbeRuns == x.runs ? M : x.runs)});
        decide("w = " + g(x.w) + ": " + std::to_string(x.outcome.jammed) + " of " +
               std::to_string(x.outcome.runs) + " runs jammed by t = " + g(x.outcome.horizon) +
               (timed(x) ? " (less than 3 × their ⟨τ⟩ = " + g(mean_of(x.taus)) + ")" : "") +
               "; horizon doubled to t = " + g(steps * scene_.run.dt));
      }
    // Probes of 2 runs whose τ is measurable become full widths.
    for (const auto& [k, x] : widths_)
      if (x.have && !x.lost && x.runs < M && x.w > floor_w && eligible(x))
        wants.push_back({x.w, x.steps, M});
    if (!wants.empty()) {
      if (!run_batch(wants)) return finish();
      continue;
    }
    const bool fitted = fit(ws, taus);
    const auto all = outcomes();
    r_.bracket = bracket_from_runs(all);
    if (!fitted) {
      // Too few measurable widths: fill the gaps of the window at half the spacing.
      double top = floor_w;
      for (double w : ws)
        top = std::max(top, w);
      std::vector<Want> fill;
      std::vector<double> sorted;
      for (const auto& [k, x] : widths_)
        if (x.have && !x.lost && x.w >= floor_w && x.w <= r_.bracket.w_none_jammed)
          sorted.push_back(x.w);
      for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
        const double mid = snap(0.5 * (sorted[i] + sorted[i + 1]));
        if (mid > sorted[i] && mid < sorted[i + 1]) fill.push_back({mid, first_steps_, M});
      }
      if (fill.empty()) {
        r_.why_not = "τ is measurable at " + std::to_string(ws.size()) +
                     " widths only (a fit needs 3): the runs jam during their start-up up to w = " +
                     g(floor_w) + " and do not all jam by their horizon above; the window is " +
                     "narrower than the width grid " + g(quantum_) + " resolves";
        return finish();
      }
      decide("only " + std::to_string(ws.size()) + " widths with τ measurable; " +
             std::to_string(fill.size()) + " more between the ones there are");
      if (!run_batch(fill)) return finish();
      continue;
    }
    r_.contradictions = check_fit_against_runs(
        r_.w_c, r_.w_c_error, [&](double w) { return predicted(w); }, all);
    const double top = *std::max_element(ws.begin(), ws.end());
    // A width the fit contradicts below w_c: the runs' next width goes between it and the fit.
    double lowest_contradicted = HUGE_VAL;
    for (const auto& c : r_.contradictions)
      if (c.below) lowest_contradicted = std::min(lowest_contradicted, c.w);
    if (std::isfinite(lowest_contradicted)) {
      const double mid = snap(0.5 * (top + lowest_contradicted));
      if (mid > top && mid < lowest_contradicted && !widths_.count(key(mid))) {
        decide("the fit (w_c = " + g(r_.w_c) +
               ") is contradicted at w = " + g(lowest_contradicted) + "; " + std::to_string(M) +
               " runs at w = " + g(mid) + ", between it and the largest fitted width " + g(top));
        if (!run_batch({{mid, first_steps_, M}})) return finish();
        continue;
      }
      r_.why_not = "the runs contradict the τ-divergence fit: " + r_.contradictions.front().text +
                   "; the transition is sharper than the fitted "
                   "law, and w_c is bracketed by the runs to the width grid (" +
                   g(quantum_) + ")";
      return finish();
    }
    // A width above w_c where runs jam: more seeds there first; if it holds with M, no answer.
    bool above_open = false;
    for (const auto& c : r_.contradictions) {
      if (c.below) continue;
      const WidthState& x = widths_[key(snap(c.w))];
      if (x.runs < M) {
        decide(c.text + "; " + std::to_string(M) + " runs there");
        if (!run_batch({{x.w, x.steps, M}})) return finish();
        above_open = true;
        break;
      }
      r_.why_not = "the runs contradict the τ-divergence fit: " + c.text;
      return finish();
    }
    if (above_open) continue;
    // The fit puts w_c above the upper end: look longer there if the fit says runs would jam.
    if (r_.bracket.has_upper && r_.w_c > r_.bracket.w_none_jammed) {
      const WidthState& x = widths_[key(r_.bracket.w_none_jammed)];
      const double tau = predicted(x.w);
      if (x.steps < longest_steps_ && 3 * tau > x.outcome.horizon) {
        const std::int64_t steps = std::min(
            longest_steps_, std::max(2 * x.steps, horizon_steps(3 * tau / scene_.derived.period)));
        decide("the fit puts w_c = " + g(r_.w_c) + " above w = " + g(x.w) +
               ", where no run jammed by t = " + g(x.outcome.horizon) + " but the fit's ⟨τ⟩ is " +
               g(tau) + "; horizon there raised to t = " + g(steps * scene_.run.dt));
        if (!run_batch({{x.w, steps, x.runs}})) return finish();
        continue;
      }
    }
    // The runs' own bracket at the longest horizon: its upper end is looked at that long.
    if (r_.bracket.has_upper) {
      const WidthState& x = widths_[key(r_.bracket.w_none_jammed)];
      if (x.steps < longest_steps_) {
        decide("w = " + g(x.w) + ": no run jammed by t = " + g(x.outcome.horizon) +
               "; horizon raised to the longest, t = " + g(longest_steps_ * scene_.run.dt) +
               ", for the runs' own bracket");
        if (!run_batch({{x.w, longest_steps_, x.runs}})) return finish();
        continue;
      }
    }
    if (r_.w_c_error <= o_.precision) {
      r_.answered = true;
      return finish();
    }
    // More seeds where they move w_c most; or, with 3 widths only, a fourth for a free α.
    if (ws.size() < 4 && r_.bracket.has_upper) {
      const double mid = snap(0.5 * (top + r_.bracket.w_none_jammed));
      if (mid > top && mid < r_.bracket.w_none_jammed && !widths_.count(key(mid))) {
        decide("3 fitted widths; one more at w = " + g(mid));
        if (!run_batch({{mid, first_steps_, M}})) return finish();
        continue;
      }
    }
    std::size_t best = 0;
    double best_share = -1;
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const double share = width_share(i, ws, taus);
      if (share > best_share) best_share = share, best = i;
    }
    const WidthState& x = widths_[key(ws[best])];
    decide("w_c = " + g(r_.w_c) + " ± " + g(r_.w_c_error) + " (" + r_.w_c_source +
           "), above the precision " + g(o_.precision) + "; " + std::to_string(M) +
           " more seeds at w = " + g(x.w) + " (its runs alone move w_c by " + g(best_share) + ")");
    if (!run_batch({{x.w, x.steps, x.runs + M}})) return finish();
  }
  r_.why_not = "no answer within " + std::to_string(kRounds) + " refinement steps";
  finish();
}

void Search::finish() {
  std::vector<double> ws;
  std::vector<std::vector<double>> taus;
  fit(ws, taus);
  const auto all = outcomes();
  r_.bracket = bracket_from_runs(all);
  if (!r_.w_c_source.empty()) {
    r_.contradictions = check_fit_against_runs(
        r_.w_c, r_.w_c_error, [&](double w) { return predicted(w); }, all);
    r_.finding = transition_finding(r_.contradictions, r_.bracket);
    if (!r_.contradictions.empty()) r_.answered = false;
  } else {
    r_.contradictions.clear();
  }
  if (!r_.answered && r_.why_not.empty())
    r_.why_not = r_.w_c_source.empty()
                     ? "no τ-divergence fit"
                     : "the error " + g(r_.w_c_error) + " is above the precision " +
                           g(o_.precision) + " asked for";
  r_.widths.clear();
  for (const auto& [k, x] : widths_) {
    if (!x.have || x.lost) continue;
    FindWcWidth out;
    out.w = x.w, out.steps = x.steps, out.outcome = x.outcome, out.found = x.found,
    out.startup = x.startup, out.summary = x.summary;
    out.tau_mean = out.tau_error = NAN;
    if (!x.taus.empty()) {
      double m = 0, ss = 0;
      for (double t : x.taus)
        m += t;
      m /= x.taus.size();
      for (double t : x.taus)
        ss += (t - m) * (t - m);
      out.tau_mean = m;
      out.tau_error =
          x.taus.size() > 1 ? std::sqrt(ss / (x.taus.size() * (x.taus.size() - 1.0))) : NAN;
    }
    out.in_fit = eligible(x);
    r_.widths.push_back(std::move(out));
  }
  r_.runs_total = spent_;
}

} // namespace

void check_search_options(double precision, int runs_per_width, int jobs, int max_runs,
                          const std::string& out_dir) {
  if (!(precision > 0) || !(precision <= 0.5))
    throw SweepError("--precision " + g(precision) + ": expected a number in (0, 0.5]");
  if (runs_per_width < 2)
    throw SweepError("--runs-per-width " + std::to_string(runs_per_width) +
                     ": expected an integer >= 2 (a bootstrap needs two runs a width)");
  if (jobs < 1) throw SweepError("--jobs " + std::to_string(jobs) + ": expected an integer >= 1");
  if (max_runs < 10)
    throw SweepError("--max-runs " + std::to_string(max_runs) + ": expected an integer >= 10");
  if (out_dir.empty()) throw SweepError("--out: expected a folder");
}

std::string read_search_scene(std::string& scene_path) {
  std::error_code ec;
  scene_path = fs::absolute(scene_path, ec).lexically_normal().string();
  std::ifstream in(scene_path);
  if (!in) throw SweepError(scene_path + ": cannot be read; expected a scene file (TOML)");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

FindWcResult find_critical_width(const FindWcOptions& given) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = cpu_seconds_now();
  FindWcOptions o = given;
  check_search_options(o.precision, o.runs_per_width, o.jobs, o.max_runs, o.out_dir);
  const std::string scene_text = read_search_scene(o.scene_path);
  Scene scene;
  try {
    scene = load_scene_file(o.scene_path, o.overrides);
  } catch (const std::exception& e) {
    throw SweepError(e.what());
  }
  if (scene.run.initial != InitialCondition::Rest)
    throw SweepError("run.initial = comoving: find-wc times the transition from rest (the τ "
                     "divergence); expected rest");
  if (scene.output.timeseries_every < 1)
    throw SweepError("output.timeseries_every = 0: the runs' J/J~(t) is what τ is read from; "
                     "expected a number of steps >= 1");
  adopt_settings_folder(o.out_dir, "find-wc.txt", settings(o, scene_text), "find-wc");
  FindWcResult r;
  r.period = scene.derived.period, r.a = scene.tube.a, r.strain_rate = scene.control.strain_rate;
  r.notes.push_back("the runs write no VTK frames and no /fields (output.frame_every, "
                    "frames_per_period and fields_every = 0; --set them to have them), and stop "
                    "once jammed (run.stop_when = \"jammed\", whatever the scene says)");
  if (o.say) o.say("note: " + r.notes.back());
  if (o.executable.empty()) o.executable = own_executable();
  Search search(o, scene, r);
  search.run();
  r.cpu_seconds = cpu_seconds_now() - cpu_start;
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // CPU time over every invocation that worked on this folder.
  const fs::path cpu_log = fs::path(o.out_dir) / "cpu-seconds.txt";
  {
    std::ofstream out(cpu_log, std::ios::app);
    out << number("%.3f", r.cpu_seconds) << "\n";
  }
  {
    std::ifstream cin(cpu_log);
    double v = 0;
    while (cin >> v)
      r.cpu_seconds_all += v;
  }
  draw_search_figures(
      o.out_dir, [&](const std::string& dir) { find_wc_figures(r, dir, r.plots); }, r.plot_notes);
  r.report_path = (fs::path(o.out_dir) / "report.md").string();
  std::ofstream report(r.report_path);
  report << find_wc_report(r, o);
  return r;
}

std::string report_number(const char* pattern, double v) {
  std::string text(64, '\0');
  text.resize(std::max(0, std::snprintf(text.data(), text.size(), pattern, v)));
  return text;
}

void draw_search_figures(const std::string& out_dir,
                         const std::function<void(const std::string& plots_dir)>& draw,
                         std::vector<std::string>& plot_notes) {
  const fs::path plots = fs::path(out_dir) / "plots";
  fs::create_directories(plots);
  if (!plots_available()) {
    plot_notes.push_back(std::string(kPlotsMissing) + ": no figures");
    return;
  }
  try {
    draw(plots.string());
  } catch (const std::exception& e) {
    plot_notes.push_back(std::string("figures not drawn: ") + e.what());
  }
}

std::string search_report_tail(const std::vector<std::string>& notes,
                               const std::vector<std::string>& plots,
                               const std::vector<std::string>& plot_notes) {
  std::ostringstream md;
  if (!notes.empty()) {
    md << "\n## Notes\n\n";
    for (const auto& n : notes)
      md << "- " << n << "\n";
  }
  md << "\n## Plots\n\n";
  for (const auto& p : plots)
    md << "- `plots/" << fs::path(p).filename().string() << "`\n";
  for (const auto& p : plot_notes)
    md << "- " << p << "\n";
  return md.str();
}

namespace {
Figure figure(const std::string& title, const std::string& subtitle, const std::string& x,
              const std::string& y) {
  Figure f;
  f.title = title, f.subtitle = subtitle, f.x_label = x, f.y_label = y;
  return f;
}
} // namespace

std::vector<Layout> find_wc_figures(const FindWcResult& r, const std::string& plots_dir,
                                    std::vector<std::string>& written) {
  std::vector<Layout> layouts;
  auto save = [&](const Figure& f, const std::string& name) {
    if (f.curves.empty()) return;
    const std::string path = (fs::path(plots_dir) / name).string();
    layouts.push_back(save_png(f, path));
    written.push_back(path);
  };
  const std::string subtitle = "ε̇ = " + g(r.strain_rate) + ", from rest";
  Curve measured, fitted, others;
  measured.points = true, measured.line = false, measured.color = 2,
  measured.label = "⟨τ⟩, in the fit";
  others.points = true, others.line = false, others.color = 3, others.symbol = 2,
  others.label = "⟨τ⟩, not in the fit";
  for (const auto& x : r.widths) {
    if (!std::isfinite(x.tau_mean)) continue;
    Curve& c = x.in_fit ? measured : others;
    c.x.push_back(x.w), c.y.push_back(x.tau_mean);
    c.y_error.push_back(std::isfinite(x.tau_error) ? x.tau_error : 0);
  }
  const bool alpha1 = r.w_c_source == "α = 1" || (!r.fit.ok && r.fit.ok_alpha1);
  if (!r.w_c_source.empty() && !measured.x.empty()) {
    const double lo = *std::min_element(measured.x.begin(), measured.x.end());
    const double hi = lo + 0.98 * (r.w_c - lo);
    for (int k = 0; k <= 60; ++k) {
      const double w = lo + (hi - lo) * k / 60.0;
      fitted.x.push_back(w);
      fitted.y.push_back(alpha1 ? r.fit.amplitude_alpha1 / (r.w_c - w)
                                : r.fit.amplitude * std::pow(r.w_c - w, -r.fit.alpha));
    }
    fitted.color = 1, fitted.line_style = 2,
    fitted.label = "fit, " + r.w_c_source + ": w#dc#u = " + number("%.4f", r.w_c);
  }
  {
    Figure f = figure("Transition time against the width", subtitle, "w", "⟨τ⟩");
    f.log_y = true;
    for (const Curve* c : {&measured, &others, &fitted})
      if (!c->x.empty()) f.curves.push_back(*c);
    save(f, "tau_vs_w.png");
  }
  {
    Figure f = figure("Inverse transition time against the width",
                      subtitle + "; 1/⟨τ⟩ reaches 0 at w#dc#u for α = 1", "w", "1/⟨τ⟩");
    auto invert = [](Curve c) {
      for (std::size_t i = 0; i < c.y.size(); ++i) {
        if (!c.y_error.empty()) c.y_error[i] = c.y_error[i] / (c.y[i] * c.y[i]);
        c.y[i] = 1 / c.y[i];
      }
      return c;
    };
    if (!measured.x.empty()) f.curves.push_back(invert(measured));
    if (!others.x.empty()) f.curves.push_back(invert(others));
    if (r.fit.ok_alpha1 && !measured.x.empty()) {
      Curve line;
      const double lo = *std::min_element(measured.x.begin(), measured.x.end());
      line.x = {lo, r.fit.w_c_alpha1};
      line.y = {(r.fit.w_c_alpha1 - lo) / r.fit.amplitude_alpha1, 0};
      line.color = 1, line.line_style = 2,
      line.label = "α = 1: w#dc#u = " + number("%.4f", r.fit.w_c_alpha1);
      f.curves.push_back(line);
    }
    save(f, "inverse_tau_vs_w.png");
  }
  {
    Figure f = figure("Mean flux of the widths used",
                      subtitle + "; dashed: stopped runs held at their jammed level", "t", "⟨J⟩/J̃");
    std::size_t k = 0;
    for (const auto& x : r.widths) {
      if (x.summary.t.empty() || !(x.in_fit || x.outcome.jammed < x.outcome.runs)) continue;
      Curve c;
      // Every 4th sample: the curves are smooth on that scale and the file stays small.
      for (std::size_t i = 0; i < x.summary.t.size(); i += 4)
        c.x.push_back(x.summary.t[i]), c.y.push_back(x.summary.J_mean[i]);
      double last_stop = 0;
      bool all_stopped = true;
      for (const auto& run : x.summary.runs) {
        if (std::isfinite(run.t_stop))
          last_stop = std::max(last_stop, run.t_stop);
        else
          all_stopped = false;
      }
      if (all_stopped) c.measured_until = last_stop;
      c.color = palette_color(k++);
      c.label = "w = " + g(x.w);
      f.curves.push_back(std::move(c));
    }
    save(f, "flux_vs_time.png");
  }
  return layouts;
}

std::string find_wc_report(const FindWcResult& r, const FindWcOptions& o) {
  std::ostringstream md;
  auto pm = [](double v, double e) { return number("%.4f", v) + " ± " + number("%.4f", e); };
  md << "# perigran find-wc\n\nScene `" << o.scene_path << "`";
  for (const auto& s : o.overrides)
    md << " `--set " << s << "`";
  md << "; precision " << g(o.precision) << ", " << o.runs_per_width << " runs per width.\n\n"
     << "## Summary\n\n";
  auto quality = [](double chi2, int dof) {
    const std::string q = fit_quality_text(chi2, dof);
    return q.empty() ? q : "; " + q;
  };
  if (!r.w_c_source.empty())
    md << "    w_c (tau divergence) = " << pm(r.w_c, r.w_c_error) << "  (" << r.w_c_source
       << " fit over " << r.fit.points << " widths; error: bootstrap over runs)"
       << (r.answered ? "" : "  NOT AN ANSWER: " + r.why_not) << "\n";
  else
    md << "    w_c (tau divergence): not found: " << r.why_not << "\n";
  if (r.fit.ok && !r.fit.w_c_at_bound)
    md << "    free α: w_c = " << pm(r.fit.w_c, r.fit.w_c_error)
       << ", alpha = " << number("%.2f", r.fit.alpha) << " ± " << number("%.2f", r.fit.alpha_error)
       << quality(r.fit.chi2, r.fit.points - 3) << "\n";
  else if (r.fit.ok)
    md << "    free α: the best w_c lies at the end of its range (α → "
       << number("%.2f", r.fit.alpha) << "): ⟨τ⟩ grows faster than a power law\n";
  if (r.fit.ok_alpha1)
    md << "    w_c (tau divergence, alpha = 1) = " << pm(r.fit.w_c_alpha1, r.fit.w_c_alpha1_error)
       << quality(r.fit.chi2_alpha1, r.fit.points - 2) << "\n";
  md << "    w_c (the runs' own bracket): ";
  if (r.bracket.has_lower && r.bracket.has_upper)
    md << "between w = " << g(r.bracket.w_all_jammed) << " (every run jammed) and "
       << g(r.bracket.w_none_jammed) << " (no run jammed by t = " << g(r.bracket.horizon) << ")\n";
  else
    md << "not closed (lower " << (r.bracket.has_lower ? g(r.bracket.w_all_jammed) : "—")
       << ", upper " << (r.bracket.has_upper ? g(r.bracket.w_none_jammed) : "—") << ")\n";
  if (!r.finding.empty()) md << "    transition: " << r.finding << "\n";
  for (const auto& c : r.contradictions)
    md << "    flag: the τ-divergence w_c contradicts the runs: " << c.text << "\n";
  md << "    spent: " << r.widths.size() << " widths, " << r.runs_total << " runs (" << r.runs_run
     << " run now, " << r.runs_reused << " reused); CPU time " << number("%.1f", r.cpu_seconds)
     << " s this time (" << number("%.1f", r.cpu_seconds_all) << " s over every invocation), wall "
     << number("%.1f", r.wall_seconds) << " s\n";
  md << "\n## Widths\n\n| w | horizon t | runs | jammed by t | τ found | start-up jams | ⟨τ⟩ | ± "
        "(s.e.) | in the fit |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& x : r.widths)
    md << "| " << g(x.w) << " | " << g(x.outcome.horizon) << " | " << x.outcome.runs << " | "
       << x.outcome.jammed << " | " << x.found << " | " << x.startup << " | "
       << (std::isfinite(x.tau_mean) ? number("%.4g", x.tau_mean) : "—") << " | "
       << (std::isfinite(x.tau_error) ? number("%.3g", x.tau_error) : "—") << " | "
       << (x.in_fit ? "yes" : "no") << " |\n";
  md << "\n## What the search did\n\n";
  for (const auto& d : r.decisions)
    md << "- " << d << "\n";
  md << search_report_tail(r.notes, r.plots, r.plot_notes)
     << "\nThe method and its assumptions: docs/find-wc.md.\n";
  return md.str();
}

} // namespace perigran::analysis
