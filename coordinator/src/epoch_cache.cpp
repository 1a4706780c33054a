#include "pursuit/coordinator/epoch_cache.hpp"

#include <algorithm>

#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/core/fnv1a.hpp"

namespace pursuit::coordinator {

const Coalition* EpochCache::optimum(std::uint64_t inputs, std::uint64_t view,
                                     const std::string& solver) const {
  auto it = optima_.find(Key{inputs, view, solver});
  if (it == optima_.end()) return nullptr;
  ++hits_;
  return &it->second;
}

void EpochCache::keepOptimum(std::uint64_t inputs, std::uint64_t view, const std::string& solver,
                             Coalition coalition) {
  Key key{inputs, view, solver};
  if (!optima_.emplace(key, std::move(coalition)).second) return;
  optima_order_.push_back(std::move(key));
  if (optima_order_.size() > capacity_) {
    optima_.erase(optima_order_.front());
    optima_order_.pop_front();
  }
}

std::shared_ptr<const std::vector<double>> EpochCache::distances(const EpochInputs& in,
                                                                 std::uint64_t inputs) {
  auto it = distances_.find(inputs);
  if (it != distances_.end()) return it->second;
  auto table = std::make_shared<const std::vector<double>>(distanceTable(in));
  distances_.emplace(inputs, table);
  distances_order_.push_back(inputs);
  if (distances_order_.size() > kRecentInputs) {
    distances_.erase(distances_order_.front());
    distances_order_.pop_front();
  }
  return table;
}

namespace {
constexpr std::size_t kMaxVerdicts = std::size_t{1} << 20;  // ~ an epoch of 1,000 pursuers
}  // namespace

const Status* EpochCache::verdict(const std::shared_ptr<const protocol::SkillAdvertMsg>& advert,
                                  std::uint64_t inputs) const {
  auto it = verdicts_.find(advert.get());
  if (it == verdicts_.end() || it->second.inputs != inputs) return nullptr;
  return &it->second.status;
}

void EpochCache::keepVerdict(std::shared_ptr<const protocol::SkillAdvertMsg> advert, std::uint64_t inputs,
                             Status verdict) {
  if (std::find(recent_inputs_.begin(), recent_inputs_.end(), inputs) == recent_inputs_.end()) {
    recent_inputs_.push_back(inputs);  // an epoch's inputs not seen lately: forget the oldest's verdicts
    if (recent_inputs_.size() > kRecentInputs) {
      recent_inputs_.pop_front();
      std::erase_if(verdicts_, [&](const auto& v) {
        return std::find(recent_inputs_.begin(), recent_inputs_.end(), v.second.inputs) ==
               recent_inputs_.end();
      });
    }
  }
  if (verdicts_.size() >= kMaxVerdicts) verdicts_.clear();
  const protocol::SkillAdvertMsg* key = advert.get();
  verdicts_.insert_or_assign(key, Verdict{std::move(advert), inputs, std::move(verdict)});
}

std::vector<double> distanceTable(const EpochInputs& in) {
  std::vector<double> table;
  table.reserve(in.pursuers.size() * in.evaders.size());
  for (const auto& [id, at] : in.pursuers)
    for (const auto& e : in.evaders) table.push_back(world::euclideanDistance(at, e.pos));
  return table;
}

std::uint64_t inputsDigest(const EpochInputs& in) {
  Fnv1a h;
  h.word(in.epoch).word(static_cast<std::uint64_t>(in.width)).word(static_cast<std::uint64_t>(in.height));
  h.real(in.weights.omega).real(in.weights.dist).real(in.weights.tying);
  h.word(in.pursuers.size());
  for (const auto& [id, at] : in.pursuers)
    h.word(id).word(static_cast<std::uint64_t>(at.x)).word(static_cast<std::uint64_t>(at.y));
  h.word(in.evaders.size());
  for (const auto& e : in.evaders)
    h.word(e.id)
        .word(static_cast<std::uint64_t>(e.pos.x))
        .word(static_cast<std::uint64_t>(e.pos.y))
        .word(e.required);
  return h.value();
}

}  // namespace pursuit::coordinator
