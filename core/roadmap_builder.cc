#include "core/roadmap_builder.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

// nanoflann 1.4.3's dynamic index copies a tree whose root box it has not
// filled yet: GCC 12 flags that (harmlessly) as maybe-uninitialized. Clang
// has no such warning (and -Werror rejects an unknown one).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "core/check.h"
#include "core/cspace_sampler.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "core/parallel_for.h"

namespace coverwalk {
namespace {

using Clock = std::chrono::steady_clock;

// Graph nodes as points (x, y, z, w * pitch) for the k-nearest search.
struct MetricPoints {
  std::vector<std::array<double, 4>> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return points[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using MetricTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<
    nanoflann::L2_Simple_Adaptor<double, MetricPoints>, MetricPoints, 4,
    uint32_t>;

// A feasible roadmap edge between a new configuration q and graph node
// `neighbor`, with both arcs' yaws and observations.
struct EdgeEval {
  int32_t neighbor = -1;
  double yaw_in = 0.0;   // neighbor -> q
  double yaw_out = 0.0;  // q -> neighbor
  std::vector<int32_t> seen_in, seen_out;
};

struct SampleEval {
  Configuration q;
  bool free = false;
  double nearest = 0.0;  // C-space distance to the nearest graph node
  int64_t edges_tested = 0;
  std::vector<EdgeEval> edges;
  ObserveStats observe;
};

struct ViewEval {
  int32_t node = -1;
  bool found = false;
  int64_t searches = 0;
  std::string failure;  // most frequent reason when not found
  Configuration a, b;   // the view edge a -> b
  double yaw_ab = 0.0, yaw_ba = 0.0;
  std::vector<int32_t> seen_ab, seen_ba;
  SampleEval connect_a, connect_b;
  ObserveStats observe;
};

}  // namespace

bool RoadmapOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (k < 1) {
    out << "k must be >= 1, got " << k;
  } else if (!(missing_view_fraction >= 0.0 && missing_view_fraction <= 1.0)) {
    out << "missing_view_fraction must be in [0, 1], got "
        << missing_view_fraction;
  } else if (!(pitch_weight >= 0.0) || !std::isfinite(pitch_weight)) {
    out << "pitch_weight must be >= 0 m/rad, got " << pitch_weight;
  } else if (max_samples < 0) {
    out << "max_samples must be >= 0, got " << max_samples;
  } else if (!(connector_distance >= 0.0) || !std::isfinite(connector_distance)) {
    out << "connector_distance must be >= 0 m, got " << connector_distance;
  } else if (view_tries < 0) {
    out << "view_tries must be >= 0, got " << view_tries;
  } else if (!(view_edge_length > 0.0) || !std::isfinite(view_edge_length)) {
    out << "view_edge_length must be > 0 m, got " << view_edge_length;
  } else if (!(time_limit > 0.0)) {
    out << "time_limit must be > 0 s, got " << time_limit;
  } else if (max_batch < 1) {
    out << "max_batch must be >= 1, got " << max_batch;
  } else if (threads < 0) {
    out << "threads must be >= 0 (0 = all cores), got " << threads;
  } else if (stall_samples < 1) {
    out << "stall_samples must be >= 1, got " << stall_samples;
  } else if (!(progress_interval > 0.0)) {
    out << "progress_interval must be > 0 s, got " << progress_interval;
  } else {
    std::string view_error;
    if (!view_search.IsValid(&view_error)) out << "view_search: " << view_error;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

const char* RoadmapStatusName(RoadmapResult::Status status) {
  switch (status) {
    case RoadmapResult::Status::kComplete: return "complete";
    case RoadmapResult::Status::kUnobservable: return "unobservable nodes";
    case RoadmapResult::Status::kSampleLimit: return "sample limit";
    case RoadmapResult::Status::kTimeLimit: return "time limit";
    case RoadmapResult::Status::kInterrupted: return "interrupted";
  }
  return "unknown";
}

double RoadmapResult::coverage() const {
  if (graph.num_targets == 0) return 1.0;
  return static_cast<double>(graph.CountObservedTargets()) / graph.num_targets;
}

double RoadmapResult::exposed_coverage() const {
  const int32_t exposed = graph.num_targets - buried;
  if (exposed <= 0) return 1.0;
  return static_cast<double>(graph.CountObservedTargets()) / exposed;
}

std::string RoadmapResult::OneLine() const {
  std::ostringstream out;
  out << "roadmap " << RoadmapStatusName(status) << ": " << graph.num_nodes()
      << " nodes, " << graph.num_arcs() / 2 << " edges, coverage "
      << 100.0 * coverage() << "% of " << graph.num_targets << " nodes";
  if (buried > 0) {
    out << " (" << 100.0 * exposed_coverage() << "% of "
        << graph.num_targets - buried << " exposed, " << buried << " buried)";
  }
  out << ", " << graph.unobservable.size() << " unobservable, " << seconds
      << " s";
  return out.str();
}

std::string RoadmapResult::FullReport() const {
  std::ostringstream out;
  out << OneLine() << "\n"
      << "  " << message << "\n"
      << "  samples " << samples << " (collision-free " << free_samples
      << "), edges tested " << edges_tested << ", view searches "
      << view_searches << ", view edges added " << views_added << "\n"
      << "  observation: " << observe.arcs << " arcs, " << observe.candidates
      << " candidates, " << observe.rays << " rays\n"
      << "  95% coverage at " << seconds_to_95 << " s, 100% at "
      << seconds_to_100 << " s\n";
  for (const UnobservableNode& u : graph.unobservable) {
    out << "  unobservable node " << u.node << " at (" << u.position.x()
        << ", " << u.position.y() << ", " << u.position.z()
        << "): " << u.reason << "\n";
  }
  return out.str();
}

RoadmapBuilder::RoadmapBuilder(const RoadmapOptions& options,
                               const SonarModel& sonar,
                               const MotionValidator& validator)
    : options_(options), sonar_(sonar), validator_(validator) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("planner: " + error);
}

namespace {

// The state one Build call grows.
class Growth {
 public:
  Growth(const RoadmapOptions& options, const SonarModel& sonar,
         const MotionValidator& validator, const BuriedNodes* buried)
      : options_(options),
        sonar_(sonar),
        validator_(validator),
        tree_(4, points_, nanoflann::KDTreeSingleIndexAdaptorParams(16)),
        view_search_(options.view_search, sonar, validator),
        threads_(ResolveThreadCount(options.threads)),
        connector_distance_(options.connector_distance > 0.0
                                ? options.connector_distance
                                : sonar.options().max_range),
        buried_(buried),
        start_(Clock::now()) {
    const int32_t targets = sonar.structure().size();
    result_.graph.num_targets = targets;
    observed_.assign(targets, 0);
    unobserved_ = targets;
    given_up_.assign(targets, 0);
    if (buried_ != nullptr) {
      CW_CHECK(static_cast<int32_t>(buried_->buried.size()) == targets,
               "Build: buried has the wrong size for the structure");
      for (int32_t k = 0; k < targets; ++k) {
        if (!buried_->buried[k]) continue;
        given_up_[k] = 1;  // never searched for
        --unobserved_;
      }
    }
    exposed_ = unobserved_;
  }

  RoadmapResult Run(const Configuration& q0) {
    if (!validator_.cspace().Contains(q0)) {
      throw InputError("start configuration is outside the C-space box");
    }
    if (!validator_.IsFree(q0)) {
      throw InputError(
          "start configuration is in collision: the vehicle sphere touches "
          "the structure");
    }
    AddNode(q0);
    result_.graph.depot = 0;
    Trace();

    CspaceSampler sampler(validator_.cspace(), options_.seed);
    int64_t last_gain_sample = 0;
    int32_t last_unobserved = unobserved_;
    int32_t next_missing = 0;  // scan position over structure node ids
    bool done = false;
    while (!done) {
      if (Elapsed() >= options_.time_limit) {
        Finish(RoadmapResult::Status::kTimeLimit);
        break;
      }
      if (unobserved_ == 0) {
        Finish(RoadmapResult::Status::kComplete);
        break;
      }
      if (StopRequested()) {
        Finish(RoadmapResult::Status::kInterrupted);
        break;
      }
      const int32_t targets = result_.graph.num_targets;
      const bool stalled =
          result_.samples - last_gain_sample >= options_.stall_samples;
      const bool sampling = static_cast<double>(unobserved_) >=
                                options_.missing_view_fraction * exposed_ &&
                            !stalled && result_.samples < options_.max_samples;
      if (sampling) {
        AddToGraph(&sampler);
      } else {
        // Missing views for the next batch of unobserved, untried nodes.
        std::vector<int32_t> batch;
        for (int32_t k = next_missing;
             k < targets && static_cast<int>(batch.size()) < options_.max_batch;
             ++k) {
          if (!observed_[k] && !given_up_[k]) batch.push_back(k);
        }
        if (batch.empty()) {
          if (next_missing == 0 || options_.view_tries == 0) {
            // Every unobserved node has had its tries.
            Finish(result_.samples >= options_.max_samples &&
                           options_.view_tries == 0
                       ? RoadmapResult::Status::kSampleLimit
                       : RoadmapResult::Status::kUnobservable);
            done = true;
            continue;
          }
          next_missing = 0;  // wrap around once more for nodes skipped
          continue;
        }
        next_missing = batch.back() + 1;
        AddMissingViews(batch);
      }
      if (unobserved_ < last_unobserved) {
        last_unobserved = unobserved_;
        last_gain_sample = result_.samples;
      }
      Trace();
      Progress(false);
    }
    Progress(true);
    return std::move(result_);
  }

 private:
  double Elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  int32_t AddNode(const Configuration& q) {
    const int32_t id = result_.graph.AddNode(q);
    points_.points.push_back({q.position.x(), q.position.y(), q.position.z(),
                              options_.pitch_weight * q.pitch});
    tree_.addPoints(static_cast<uint32_t>(id), static_cast<uint32_t>(id));
    return id;
  }

  void AddArc(int32_t tail, int32_t head, double yaw,
              const std::vector<int32_t>& seen) {
    result_.graph.AddArc(tail, head, yaw, seen);
    for (int32_t k : seen) {
      if (!observed_[k]) {
        observed_[k] = 1;
        if (IsBuried(k)) {
          ++result_.buried_observed;
        } else {
          --unobserved_;
        }
      }
    }
  }

  // The k nearest graph nodes of q (ids < `limit`), nearest first; the
  // distance to the nearest in *nearest.
  std::vector<int32_t> Neighbors(const Configuration& q, int32_t limit,
                                 double* nearest) const {
    const std::array<double, 4> p = {q.position.x(), q.position.y(),
                                     q.position.z(),
                                     options_.pitch_weight * q.pitch};
    const size_t k = static_cast<size_t>(std::min(options_.k, limit));
    std::vector<uint32_t> ids(k);
    std::vector<double> dist(k);
    nanoflann::KNNResultSet<double, uint32_t> result(k);
    result.init(ids.data(), dist.data());
    tree_.findNeighbors(result, p.data(), nanoflann::SearchParams());
    std::vector<int32_t> out;
    *nearest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < result.size(); ++i) {
      if (static_cast<int32_t>(ids[i]) >= limit) continue;
      if (out.empty()) *nearest = std::sqrt(dist[i]);
      out.push_back(ids[i]);
    }
    return out;
  }

  // FIND_NEIGHBORS of q against the first `limit` graph nodes.
  void FindNeighbors(const Configuration& q, int32_t limit,
                     SampleEval* eval) const {
    for (int32_t j : Neighbors(q, limit, &eval->nearest)) {
      const Configuration& qj = result_.graph.nodes[j];
      ++eval->edges_tested;
      if (!validator_.IsMoveFree(qj, q)) continue;
      EdgeEval edge;
      edge.neighbor = j;
      edge.yaw_in = ArcYaw(qj.position, q.position, options_.vertical_yaw);
      edge.yaw_out = ArcYaw(q.position, qj.position, options_.vertical_yaw);
      edge.seen_in = sonar_.ObserveArc(qj, q, edge.yaw_in, &eval->observe);
      edge.seen_out = sonar_.ObserveArc(q, qj, edge.yaw_out, &eval->observe);
      eval->edges.push_back(std::move(edge));
    }
  }

  bool SeesNew(const SampleEval& eval) const {
    for (const EdgeEval& edge : eval.edges) {
      for (int32_t k : edge.seen_in) if (!observed_[k]) return true;
      for (int32_t k : edge.seen_out) if (!observed_[k]) return true;
    }
    return false;
  }

  int32_t InsertWithEdges(const SampleEval& eval) {
    const int32_t id = AddNode(eval.q);
    for (const EdgeEval& edge : eval.edges) {
      AddArc(edge.neighbor, id, edge.yaw_in, edge.seen_in);
      AddArc(id, edge.neighbor, edge.yaw_out, edge.seen_out);
    }
    return id;
  }

  // Batch size: a function of the graph only (determinism), small while the
  // graph is small so that early samples see each other.
  int BatchSize() const {
    return std::clamp(result_.graph.num_nodes() / 4, 1, options_.max_batch);
  }

  void AddToGraph(CspaceSampler* sampler) {
    const int64_t left = options_.max_samples - result_.samples;
    const int n = static_cast<int>(std::min<int64_t>(BatchSize(), left));
    std::vector<SampleEval> evals(n);
    for (SampleEval& e : evals) e.q = sampler->Next();
    result_.samples += n;
    const int32_t limit = result_.graph.num_nodes();
    ParallelFor(n, threads_, [&](int i) {
      SampleEval& e = evals[i];
      e.free = validator_.IsFree(e.q);
      if (e.free) FindNeighbors(e.q, limit, &e);
    });
    for (const SampleEval& e : evals) {
      result_.free_samples += e.free;
      result_.edges_tested += e.edges_tested;
      result_.observe += e.observe;
      if (!e.edges.empty() &&
          (!options_.require_new_coverage || SeesNew(e) ||
           e.nearest > connector_distance_)) {
        InsertWithEdges(e);
      }
    }
  }

  // Start pose for try `t` on node `node`: at the preferred range in a
  // random direction of the hemisphere the node's normal points into,
  // looking at the node; a function of (seed, node, t) only.
  SonarPose ViewStart(int32_t node, int t) const {
    uint64_t state = options_.seed * 0x9e3779b97f4a7c15ULL ^
                     (static_cast<uint64_t>(node) << 20) ^
                     static_cast<uint64_t>(t);
    SplitMix64(&state);
    const StructureNode& s = sonar_.structure().nodes[node];
    Vec3 u;
    do {
      u = Vec3(2 * UnitFromSplitMix64(&state) - 1,
               2 * UnitFromSplitMix64(&state) - 1,
               2 * UnitFromSplitMix64(&state) - 1);
    } while (u.squaredNorm() > 1.0 || u.squaredNorm() < 1e-6);
    u.normalize();
    if (u.dot(s.normal) < 0.0) u = -u;
    const double range = view_search_.preferred_range();
    SonarPose pose;
    pose.position = s.position + range * u;
    pose.yaw = std::atan2(-u.y(), -u.x());
    const CspaceBox& box = validator_.cspace();
    pose.pitch = std::clamp(std::asin(std::clamp(-u.z(), -1.0, 1.0)),
                            box.min_pitch, box.max_pitch);
    return pose;
  }

  // ADD_MISSING_VIEW and DRAW_EDGE for one node, against the first `limit`
  // graph nodes.
  void EvaluateView(int32_t node, int32_t limit, ViewEval* eval) const {
    eval->node = node;
    std::map<std::string, int> failures;
    for (int t = 0; t < options_.view_tries; ++t) {
      ++eval->searches;
      const ViewSearchResult found = view_search_.FindView(node, ViewStart(node, t));
      if (found.status != ViewSearchResult::Status::kFound) {
        ++failures[ViewSearchFailureReason(found.status)];
        continue;
      }
      // The edge across the fan moves along +-n, with its horizontal part
      // along the pose's yaw: n = -sin(pitch) (cos yaw, sin yaw, 0) +
      // cos(pitch) (0, 0, 1).
      const SonarPose& pose = found.pose;
      const SonarFrame frame = SonarFrame::FromYawPitch(pose.yaw, pose.pitch);
      const Vec3 dir = std::sin(pose.pitch) > 0.0 ? Vec3(-frame.normal)
                                                  : Vec3(frame.normal);
      const Vec3 half = 0.5 * options_.view_edge_length * dir;
      eval->a = Configuration{pose.position - half, pose.pitch};
      eval->b = Configuration{pose.position + half, pose.pitch};
      if (!validator_.IsMoveFree(eval->a, eval->b)) {
        ++failures["view edge in collision or outside the box"];
        continue;
      }
      eval->yaw_ab = ArcYaw(eval->a.position, eval->b.position, pose.yaw);
      eval->yaw_ba = ArcYaw(eval->b.position, eval->a.position, pose.yaw + kPi);
      eval->seen_ab = sonar_.ObserveArc(eval->a, eval->b, eval->yaw_ab, &eval->observe);
      if (!std::binary_search(eval->seen_ab.begin(), eval->seen_ab.end(), node)) {
        ++failures["view edge does not see the node"];
        continue;
      }
      eval->seen_ba = sonar_.ObserveArc(eval->b, eval->a, eval->yaw_ba, &eval->observe);
      eval->connect_a = SampleEval();
      eval->connect_a.q = eval->a;
      eval->connect_a.free = true;
      eval->connect_b = SampleEval();
      eval->connect_b.q = eval->b;
      eval->connect_b.free = true;
      FindNeighbors(eval->a, limit, &eval->connect_a);
      FindNeighbors(eval->b, limit, &eval->connect_b);
      if (eval->connect_a.edges.empty() || eval->connect_b.edges.empty()) {
        ++failures["view edge cannot connect to the roadmap"];
        continue;
      }
      eval->found = true;
      return;
    }
    if (options_.view_tries == 0) {
      eval->failure = "no view-search tries allowed (view_tries = 0)";
      return;
    }
    int best = 0;
    for (const auto& [reason, count] : failures) {
      if (count > best) {
        best = count;
        eval->failure = reason + " (" + std::to_string(count) + " of " +
                        std::to_string(options_.view_tries) + " tries)";
      }
    }
  }

  static std::string ViewSearchFailureReason(ViewSearchResult::Status status) {
    switch (status) {
      case ViewSearchResult::Status::kOccluded: return "always occluded";
      case ViewSearchResult::Status::kInCollision:
        return "no collision-free pose in range";
      default: return "no pose puts the node in range and field of view";
    }
  }

  void AddMissingViews(const std::vector<int32_t>& batch) {
    const int n = static_cast<int>(batch.size());
    std::vector<ViewEval> evals(n);
    const int32_t limit = result_.graph.num_nodes();
    ParallelFor(n, threads_, [&](int i) { EvaluateView(batch[i], limit, &evals[i]); });
    for (ViewEval& e : evals) {
      result_.view_searches += e.searches;
      result_.observe += e.observe;
      result_.observe += e.connect_a.observe;
      result_.observe += e.connect_b.observe;
      result_.edges_tested += e.connect_a.edges_tested + e.connect_b.edges_tested;
      if (observed_[e.node]) continue;  // seen by an edge inserted before
      if (!e.found) {
        given_up_[e.node] = 1;
        failure_[e.node] = e.failure;
        continue;
      }
      const int32_t a = InsertWithEdges(e.connect_a);
      const int32_t b = InsertWithEdges(e.connect_b);
      AddArc(a, b, e.yaw_ab, e.seen_ab);
      AddArc(b, a, e.yaw_ba, e.seen_ba);
      ++result_.views_added;
    }
  }

  bool IsBuried(int32_t k) const {
    return buried_ != nullptr && buried_->buried[k] != 0;
  }

  void Trace() {
    CoverageTracePoint point;
    point.seconds = Elapsed();
    point.samples = result_.samples;
    point.nodes = result_.graph.num_nodes();
    point.edges = result_.graph.num_arcs() / 2;
    point.coverage =
        exposed_ == 0 ? 1.0
                      : static_cast<double>(exposed_ - unobserved_) / exposed_;
    if (result_.seconds_to_95 < 0.0 && point.coverage >= 0.95) {
      result_.seconds_to_95 = point.seconds;
    }
    if (result_.seconds_to_100 < 0.0 && unobserved_ == 0) {
      result_.seconds_to_100 = point.seconds;
    }
    result_.trace.push_back(point);
    if (options_.on_batch) options_.on_batch(point);
  }

  void Progress(bool final_line) {
    if (!options_.progress) return;
    const double now = Elapsed();
    if (!final_line && now - last_progress_ < options_.progress_interval) return;
    last_progress_ = now;
    const double coverage =
        exposed_ == 0 ? 100.0 : 100.0 * (exposed_ - unobserved_) / exposed_;
    std::fprintf(stderr,
                 "roadmap: %6.2f%% covered, %d nodes, %d edges, %lld samples "
                 "(%.0f/s), %lld view searches, %.1f s%s\n",
                 coverage, result_.graph.num_nodes(),
                 result_.graph.num_arcs() / 2,
                 static_cast<long long>(result_.samples),
                 now > 0.0 ? result_.samples / now : 0.0,
                 static_cast<long long>(result_.view_searches), now,
                 final_line ? " (done)" : "");
  }

  void Finish(RoadmapResult::Status status) {
    result_.status = status;
    result_.seconds = Elapsed();
    CoverageGraph& graph = result_.graph;
    for (int32_t k = 0; k < graph.num_targets; ++k) {
      if (observed_[k]) continue;
      UnobservableNode u;
      u.node = k;
      u.position = sonar_.structure().nodes[k].position;
      auto it = failure_.find(k);
      if (IsBuried(k)) ++result_.buried;
      u.reason = IsBuried(k)            ? buried_->Reason(k)
                 : it != failure_.end() ? it->second
                 : status == RoadmapResult::Status::kTimeLimit
                     ? "not reached before the time limit"
                 : status == RoadmapResult::Status::kInterrupted
                     ? "not reached before the run was interrupted"
                     : "not reached before the sample limit";
      graph.unobservable.push_back(std::move(u));
    }
    if (status == RoadmapResult::Status::kComplete && result_.buried == 0) {
      result_.message = "every structure node is observed by some arc";
    } else if (status == RoadmapResult::Status::kComplete) {
      result_.message =
          "every structure node is observed by some arc but the " +
          std::to_string(result_.buried) + " buried ones";
    } else {
      std::ostringstream out;
      out << "coverage below 100%: " << graph.unobservable.size() << " of "
          << graph.num_targets << " structure nodes unobserved ("
          << RoadmapStatusName(status) << ")";
      result_.message = out.str();
    }
  }

  const RoadmapOptions& options_;
  const SonarModel& sonar_;
  const MotionValidator& validator_;
  MetricPoints points_;
  MetricTree tree_;
  ViewSearch view_search_;
  int threads_;
  double connector_distance_;
  const BuriedNodes* buried_;  // may be null
  Clock::time_point start_;
  double last_progress_ = -1e9;

  RoadmapResult result_;
  std::vector<uint8_t> observed_;
  int32_t unobserved_ = 0;  // targets (nodes not buried) not yet observed
  int32_t exposed_ = 0;     // targets
  std::vector<uint8_t> given_up_;
  std::map<int32_t, std::string> failure_;
};

}  // namespace

RoadmapResult RoadmapBuilder::Build(const Configuration& q0,
                                    const BuriedNodes* buried) const {
  Growth growth(options_, sonar_, validator_, buried);
  return growth.Run(q0);
}

}  // namespace coverwalk
