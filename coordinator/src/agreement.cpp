#include "pursuit/coordinator/agreement.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace pursuit::coordinator {
namespace {

constexpr std::size_t kMaxEarly = 4096;  // messages of a later epoch kept before start() reaches it

class Fnv {
 public:
  void add(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h_ ^= (v >> (8 * b)) & 0xFF;
      h_ *= 0x100000001b3ULL;
    }
  }
  void add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

std::string who(std::uint32_t id) { return "agent " + std::to_string(id); }

}  // namespace

Agreement::Agreement(std::uint32_t self, AgreementOptions options)
    : self_(self), options_(std::move(options)), solver_(makeCoalitionSolver(options_.solver)) {
  assert(solver_);
}

CoalitionProblem Agreement::problemOf(const EpochInputs& inputs, const std::vector<SkillAdvertMsg>& adverts) {
  CoalitionProblem p;
  p.width = inputs.width;
  p.height = inputs.height;
  p.weights = inputs.weights;
  p.evaders = inputs.evaders;
  std::vector<std::uint32_t> ids;
  for (const auto& a : adverts) {
    p.pursuers.push_back({a.agent_id, inputs.pursuers.at(a.agent_id), a.tasks_achieved, a.tasks_affected});
    ids.push_back(a.agent_id);
  }
  std::sort(ids.begin(), ids.end());
  // Tying: the union of what the members hold, for groups entirely inside the view; the larger value wins.
  std::map<std::pair<std::uint32_t, std::vector<std::uint32_t>>, double> tying;
  for (const auto& a : adverts)
    for (const auto& t : a.tying) {
      if (!std::all_of(t.pursuers.begin(), t.pursuers.end(), [&](std::uint32_t m) { return contains(ids, m); }))
        continue;
      if (std::none_of(p.evaders.begin(), p.evaders.end(),
                       [&](const EvaderInput& e) { return e.id == t.evader && e.required == t.pursuers.size(); }))
        continue;
      double& v = tying[{t.evader, t.pursuers}];
      v = std::max(v, t.value);
    }
  for (const auto& [key, v] : tying) p.tying.push_back({key.first, key.second, v});
  return p;
}

std::uint64_t Agreement::viewDigest(std::uint32_t epoch, const std::vector<SkillAdvertMsg>& adverts) {
  Fnv h;
  h.add(static_cast<std::uint64_t>(epoch));
  for (const auto& a : adverts) {
    h.add(static_cast<std::uint64_t>(a.agent_id));
    h.add(static_cast<std::uint64_t>(a.tasks_achieved));
    h.add(static_cast<std::uint64_t>(a.tasks_affected));
    for (const auto& t : a.tying) {
      h.add(static_cast<std::uint64_t>(t.evader));
      for (std::uint32_t m : t.pursuers) h.add(static_cast<std::uint64_t>(m));
      h.add(t.value);
    }
  }
  return h.value();
}

std::uint64_t Agreement::coalitionDigest(const Coalition& coalition) {
  Fnv h;
  for (const Group& g : coalition.groups) {
    h.add(static_cast<std::uint64_t>(g.evader));
    h.add(static_cast<std::uint64_t>(g.pursuers.size()));
    for (std::uint32_t m : g.pursuers) h.add(static_cast<std::uint64_t>(m));
  }
  return h.value();
}

AgreementOutput Agreement::start(const EpochInputs& inputs, const OwnSkills& own,
                                 const std::set<std::uint32_t>& live, std::uint64_t now) {
  AgreementOutput out;
  started_ = true;
  inputs_ = inputs;
  own_ = own;
  live_.clear();
  for (std::uint32_t id : live)
    if (knownPursuer(id)) live_.insert(id);
  live_.insert(self_);
  rounds_.clear();
  pending_.clear();
  decision_.reset();
  enterRound(0, now, out);
  replay(now, out);
  return out;
}

void Agreement::replay(std::uint64_t now, AgreementOutput& out) {
  auto take = [&](auto& early, auto handle) {
    auto current = std::move(early);
    early.clear();
    for (const auto& m : current) {
      if (m.epoch > inputs_.epoch) early.push_back(m);
      else if (m.epoch == inputs_.epoch) {
        AgreementOutput o = (this->*handle)(m, now);
        if (o.advert) out.advert = o.advert;
        if (o.proposal) out.proposal = o.proposal;
        if (o.commit) out.commit = o.commit;
        out.decided = out.decided || o.decided;
        out.rejected.insert(out.rejected.end(), o.rejected.begin(), o.rejected.end());
      }
    }
  };
  take(early_adverts_, &Agreement::onAdvert);
  take(early_proposals_, &Agreement::onProposal);
  take(early_commits_, &Agreement::onCommit);
}

std::optional<std::string> Agreement::invalidAdvert(const SkillAdvertMsg& m) const {
  if (!knownPursuer(m.agent_id)) return "unknown pursuer";
  if (m.tasks_achieved > m.tasks_affected) return "tasks_achieved exceeds tasks_affected";
  if (std::abs(m.omega - pursuerProcessingDegree(m.tasks_achieved, m.tasks_affected)) > 1e-9)
    return "omega does not match its ts/ta";
  const Cell at = inputs_.pursuers.at(m.agent_id);
  if (m.distances.size() != inputs_.evaders.size()) return "Dist does not list every active evader";
  for (const auto& e : inputs_.evaders) {
    auto it = std::find_if(m.distances.begin(), m.distances.end(), [&](auto& d) { return d.evader == e.id; });
    if (it == m.distances.end()) return "Dist misses evader " + std::to_string(e.id);
    if (!(std::abs(it->distance - world::euclideanDistance(at, e.pos)) <= 1e-6))
      return "Dist to evader " + std::to_string(e.id) + " does not match the positions";
  }
  for (const auto& t : m.tying) {
    if (!(t.value >= 0.0 && t.value <= 1.0)) return "tying value outside [0, 1]";
    if (!std::is_sorted(t.pursuers.begin(), t.pursuers.end()) ||
        std::adjacent_find(t.pursuers.begin(), t.pursuers.end()) != t.pursuers.end())
      return "tying group not a sorted set";
    if (!contains(t.pursuers, m.agent_id)) return "tying entry of a group it was not in";
    for (std::uint32_t id : t.pursuers)
      if (!knownPursuer(id)) return "tying group names unknown pursuer " + std::to_string(id);
  }
  return std::nullopt;
}

void Agreement::enterRound(std::uint32_t round, std::uint64_t now, AgreementOutput& out) {
  round_ = round;
  // The deadline doubles with every round (up to 32×), so that a network slower than the timeout still
  // lets a round finish once it is stable.
  deadline_ = now + (options_.round_timeout_ms << std::min<std::uint32_t>(round, 5));
  SkillAdvertMsg a;
  a.epoch = inputs_.epoch;
  a.round = round;
  a.agent_id = self_;
  a.tasks_achieved = own_.tasks_achieved;
  a.tasks_affected = own_.tasks_affected;
  a.omega = pursuerProcessingDegree(own_.tasks_achieved, own_.tasks_affected);
  const Cell at = inputs_.pursuers.at(self_);
  for (const auto& e : inputs_.evaders) a.distances.push_back({e.id, world::euclideanDistance(at, e.pos)});
  a.tying = own_.tying;
  rounds_[round].adverts[self_] = a;
  out.advert = a;
  evaluate(now, out);
}

void Agreement::evaluate(std::uint64_t now, AgreementOutput& out) {
  if (decision_) return;
  Round& r = rounds_[round_];
  if (!r.mine) {
    for (std::uint32_t id : live_)
      if (!r.adverts.count(id)) return;  // the view is not complete yet
    std::vector<SkillAdvertMsg> view_adverts;
    r.view.clear();
    for (std::uint32_t id : live_) {
      view_adverts.push_back(r.adverts.at(id));
      r.view.push_back(id);
    }
    r.coalition = solver_->solve(problemOf(inputs_, view_adverts)).coalition;
    RoleProposalMsg p;
    p.epoch = inputs_.epoch;
    p.round = round_;
    p.agent_id = self_;
    p.view_digest = viewDigest(inputs_.epoch, view_adverts);
    p.coalition_digest = coalitionDigest(r.coalition);
    for (const Group& g : r.coalition.groups)
      if (contains(g.pursuers, self_)) {
        p.evader = g.evader;
        p.members = g.pursuers;
      }
    r.mine = p;
    r.proposals[self_] = p;
    out.proposal = p;
  }
  bool complete = true;
  for (std::uint32_t id : r.view) {
    auto it = r.proposals.find(id);
    if (it == r.proposals.end()) {
      complete = false;
      continue;
    }
    if (it->second.view_digest != r.mine->view_digest || it->second.coalition_digest != r.mine->coalition_digest) {
      nextRound(now, out);  // the digests differ: a new round with the live view
      return;
    }
  }
  if (complete) commit(r, round_, out);
}

void Agreement::commit(const Round& r, std::uint32_t round, AgreementOutput& out) {
  AgreementDecision d;
  d.epoch = inputs_.epoch;
  d.round = round;
  d.view = r.view;
  d.coalition = r.coalition;
  d.coalition_digest = r.mine->coalition_digest;
  d.evader = r.mine->evader;
  d.members = r.mine->members;
  view_digest_ = r.mine->view_digest;
  decision_ = std::move(d);
  out.commit = commitMessage();
  out.decided = true;
}

RoleCommitMsg Agreement::commitMessage() const {
  RoleCommitMsg c;
  c.epoch = decision_->epoch;
  c.round = decision_->round;
  c.agent_id = self_;
  c.view_digest = view_digest_;
  c.coalition_digest = decision_->coalition_digest;
  c.view = decision_->view;
  c.tsd = decision_->coalition.tsd;
  return c;
}

std::optional<AgreementDecision> Agreement::verify(const RoleCommitMsg& m) const {
  auto round = rounds_.find(m.round);
  if (round == rounds_.end()) return std::nullopt;
  std::vector<SkillAdvertMsg> view_adverts;
  for (std::uint32_t id : m.view) {
    auto a = round->second.adverts.find(id);
    if (a == round->second.adverts.end()) return std::nullopt;
    view_adverts.push_back(a->second);
  }
  if (viewDigest(inputs_.epoch, view_adverts) != m.view_digest) return std::nullopt;
  AgreementDecision d;
  d.epoch = m.epoch;
  d.round = m.round;
  d.view = m.view;
  d.coalition = solver_->solve(problemOf(inputs_, view_adverts)).coalition;
  d.coalition_digest = coalitionDigest(d.coalition);
  if (d.coalition_digest != m.coalition_digest) return std::nullopt;
  for (const Group& g : d.coalition.groups)
    if (contains(g.pursuers, self_)) {
      d.evader = g.evader;
      d.members = g.pursuers;
    }
  return d;
}

void Agreement::adopt(AgreementDecision d, std::uint64_t view_digest, AgreementOutput& out) {
  view_digest_ = view_digest;
  decision_ = std::move(d);
  out.commit = commitMessage();
  out.decided = true;
}

AgreementOutput Agreement::onAdvert(const SkillAdvertMsg& m, std::uint64_t now) {
  AgreementOutput out;
  if (!started_ || m.epoch > inputs_.epoch) {
    if (early_adverts_.size() < kMaxEarly) early_adverts_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: stale epoch " + std::to_string(m.epoch));
    return out;
  }
  if (auto why = invalidAdvert(m)) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: " + *why);
    return out;
  }
  if (m.agent_id == self_) return out;
  auto& adverts = rounds_[m.round].adverts;
  auto known = adverts.find(m.agent_id);
  if (known != adverts.end()) {
    if (viewDigest(0, {known->second}) != viewDigest(0, {m}))
      out.rejected.push_back("advert from " + who(m.agent_id) + " refused: it changed its skills within round " +
                             std::to_string(m.round));
    return out;
  }
  adverts.emplace(m.agent_id, m);
  if (decision_) {
    if (m.round > decision_->round) out.commit = commitMessage();  // answer later rounds with the commit
  } else if (m.round > round_) {
    enterRound(m.round, now, out);  // a peer saw a failure: follow it to its round
  } else if (m.round == round_) {
    evaluate(now, out);
  }
  retryPending(out);
  return out;
}

AgreementOutput Agreement::onProposal(const RoleProposalMsg& m, std::uint64_t now) {
  AgreementOutput out;
  if (!started_ || m.epoch > inputs_.epoch) {
    if (early_proposals_.size() < kMaxEarly) early_proposals_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch || m.agent_id == self_) return out;
  if (!knownPursuer(m.agent_id)) {
    out.rejected.push_back("proposal from " + who(m.agent_id) + " refused: unknown pursuer");
    return out;
  }
  auto& proposals = rounds_[m.round].proposals;
  auto known = proposals.find(m.agent_id);
  if (known != proposals.end()) {
    if (known->second.view_digest != m.view_digest || known->second.coalition_digest != m.coalition_digest)
      out.rejected.push_back("proposal from " + who(m.agent_id) + " refused: a second, different one in round " +
                             std::to_string(m.round));
    return out;
  }
  proposals.emplace(m.agent_id, m);
  if (decision_) {
    if (m.round > decision_->round) out.commit = commitMessage();
  } else if (m.round > round_) {
    enterRound(m.round, now, out);
  } else if (m.round == round_) {
    evaluate(now, out);
  }
  return out;
}

AgreementOutput Agreement::onCommit(const RoleCommitMsg& m, std::uint64_t now) {
  (void)now;
  AgreementOutput out;
  if (!started_ || m.epoch > inputs_.epoch) {
    if (early_commits_.size() < kMaxEarly) early_commits_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch || m.agent_id == self_) return out;
  // The sender need not be in the view: an agent the others had lost adopts their coalition and idles.
  if (!knownPursuer(m.agent_id) || m.view.empty() || !std::is_sorted(m.view.begin(), m.view.end()) ||
      std::adjacent_find(m.view.begin(), m.view.end()) != m.view.end() ||
      !std::all_of(m.view.begin(), m.view.end(), [&](std::uint32_t id) { return knownPursuer(id); })) {
    out.rejected.push_back("commit from " + who(m.agent_id) + " refused: its view is not a set of known pursuers");
    return out;
  }
  pending_[m.agent_id] = m;
  retryPending(out);
  return out;
}

void Agreement::retryPending(AgreementOutput& out) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    const RoleCommitMsg& m = it->second;
    if (decision_ && decision_->coalition_digest == m.coalition_digest) {
      it = pending_.erase(it);
      continue;
    }
    auto d = verify(m);
    if (!d) {  // not verifiable yet (adverts missing) or never (does not match its view): keep or drop
      if (hasAllAdverts(m)) {
        out.rejected.push_back("commit from " + who(m.agent_id) + " refused: it is not the optimum of its view");
        it = pending_.erase(it);
      } else {
        ++it;
      }
      continue;
    }
    // Adopt a verified commit; across a healed partition the larger view, then the lower digest, wins.
    const bool wins = !decision_ || d->view.size() > decision_->view.size() ||
                      (d->view.size() == decision_->view.size() && d->coalition_digest < decision_->coalition_digest);
    if (wins) adopt(std::move(*d), m.view_digest, out);
    it = pending_.erase(it);
  }
}

bool Agreement::hasAllAdverts(const RoleCommitMsg& m) const {
  auto round = rounds_.find(m.round);
  if (round == rounds_.end()) return false;
  return std::all_of(m.view.begin(), m.view.end(), [&](std::uint32_t id) { return round->second.adverts.count(id); });
}

AgreementOutput Agreement::onPeerLost(std::uint32_t id, std::uint64_t now) {
  AgreementOutput out;
  if (id == self_ || !live_.erase(id) || !started_ || decision_) return out;
  const Round& r = rounds_[round_];
  if (r.mine && contains(r.view, id)) nextRound(now, out);  // a view member's lease ran out
  else evaluate(now, out);
  return out;
}

AgreementOutput Agreement::onPeerAlive(std::uint32_t id, std::uint64_t now) {
  AgreementOutput out;
  if (!knownPursuer(id) || !live_.insert(id).second || !started_ || decision_) return out;
  evaluate(now, out);
  return out;
}

AgreementOutput Agreement::onTimer(std::uint64_t now) {
  AgreementOutput out;
  if (!started_ || decision_ || now < deadline_) return out;
  nextRound(now, out);  // a proposal (or an advert) is missing at the round deadline
  return out;
}

}  // namespace pursuit::coordinator
