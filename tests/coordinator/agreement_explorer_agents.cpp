// One agent of the explorer (agreement_explorer_model.hpp): its local states, each an Agreement reached by
// replaying a history of inputs into a fresh instance (Agreement cannot be copied), interned by stateDigest;
// the step an input makes from a local state, computed once; and the messages, interned by their digest.
// Test code; one thread.
#include <set>

#include "agreement_explorer_model.hpp"

namespace pursuit::coordinator::testing::explorer {

// The digest of what a receiver reads of a message (a commit's tsd and deliveries are informative only).
std::uint64_t messageDigest(const Message& message) {
  Digest d;
  d.add(message.index());
  if (const auto* a = std::get_if<SkillAdvertMsg>(&message)) {
    d.add(a->epoch).add(a->round).add(a->agent_id).add(a->tasks_achieved).add(a->tasks_affected);
    d.add(static_cast<std::uint64_t>(a->omega * 1e9));
    for (const auto& e : a->distances) d.add(e.evader).add(static_cast<std::uint64_t>(e.distance * 1e9));
    for (const auto& t : a->tying)
      d.add(t.evader).add(t.pursuers).add(static_cast<std::uint64_t>(t.value * 1e9));
    d.add(static_cast<std::uint64_t>(static_cast<std::int64_t>(a->vote_round)));
    d.add(a->vote_view_digest).add(a->vote_coalition_digest).add(a->vote_view);
  } else if (const auto* p = std::get_if<RoleProposalMsg>(&message)) {
    d.add(p->epoch).add(p->round).add(p->agent_id).add(p->view_digest).add(p->coalition_digest);
    d.add(static_cast<std::uint64_t>(p->evader)).add(p->members);
  } else {
    const auto& c = std::get<RoleCommitMsg>(message);
    d.add(c.epoch).add(c.round).add(c.agent_id).add(c.view_digest).add(c.coalition_digest).add(c.view);
  }
  return d.value();
}

const Sent* Explorer::intern(const Message& m, int sender) {
  const std::uint64_t d = messageDigest(m);
  auto it = messages_.find(d);
  if (it == messages_.end()) it = messages_.emplace(d, std::make_unique<Sent>(Sent{m, d, sender})).first;
  return it->second.get();
}

int Explorer::intern(std::vector<Input> history, const Agreement& a) {
  const std::uint64_t d = a.stateDigest();
  auto [it, fresh] = local_index_.emplace(d, static_cast<int>(locals_.size()));
  if (fresh) {
    Local l;
    l.history = std::move(history);
    l.digest = d;
    l.phase = a.phase();
    l.round = a.round();
    l.decision = a.decision();
    for (int i = 0; i < n_; ++i)
      if (a.isLive(ids_[i])) l.live |= bit(i);
    for (const Input& in : l.history)
      if (in.kind == Input::kDeliver)
        if (const auto* c = std::get_if<RoleCommitMsg>(&in.message->message))
          l.commit_rounds.insert(c->round);
    l.local_fault = localFault(l);
    locals_.push_back(std::move(l));
  }
  return it->second;
}

AgreementOutput Explorer::feed(Agreement& a, int agent, const Input& in) const {
  switch (in.kind) {
    case Input::kStart: {
      std::set<std::uint32_t> peers;
      for (int i = 0; i < n_; ++i)
        if (in.live & bit(i)) peers.insert(ids_[i]);
      return a.start(instance_.inputs, instance_.skills[agent], peers, 0);
    }
    case Input::kDeliver:
      return std::visit(
          [&](const auto& m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, SkillAdvertMsg>)
              return a.onAdvert(m, 0);
            else if constexpr (std::is_same_v<T, RoleProposalMsg>)
              return a.onProposal(m, 0);
            else
              return a.onCommit(m, 0);
          },
          in.message->message);
    case Input::kLost:
      return a.onPeerLost(in.peer, 0);
    case Input::kAlive:
      return a.onPeerAlive(in.peer, 0);
    case Input::kTimer:
      return a.onTimer(a.deadline());
  }
  return {};
}

const Step& Explorer::apply(int agent, int from, const Input& in) {
  const std::uint64_t input = in.digest();
  const std::uint64_t cache_key = Digest().add(static_cast<std::uint64_t>(from)).add(input).value();
  std::size_t slot = cache_key & (step_slots_.size() - 1);
  for (; step_slots_[slot] >= 0; slot = (slot + 1) & (step_slots_.size() - 1)) {
    const Step& s = steps_[step_slots_[slot]];
    if (s.from == from && s.input == input) return s;
  }
  Agreement a(ids_[agent], agreementOptions());
  for (const Input& past : locals_[from].history) (void)feed(a, agent, past);
  Step s;
  s.from = from;
  s.input = input;
  AgreementOutput out;
  try {
    out = feed(a, agent, in);
    std::vector<Input> history = locals_[from].history;
    history.push_back(in);
    s.next = intern(std::move(history), a);
  } catch (const std::exception& e) {
    s.threw = e.what();
    s.next = from;
  }
  if (out.advert) s.sent.push_back(intern(Message{*out.advert}, agent));
  if (out.proposal) s.sent.push_back(intern(Message{*out.proposal}, agent));
  if (out.commit) s.sent.push_back(intern(Message{*out.commit}, agent));
  s.rejected = std::move(out.rejected);
  s.adopted = out.decided &&
              (in.kind == Input::kAlive ||
               (in.kind == Input::kDeliver && std::holds_alternative<RoleCommitMsg>(in.message->message)));
  step_slots_[slot] = static_cast<int>(steps_.size());
  steps_.push_back(std::move(s));
  if (steps_.size() * 2 > step_slots_.size()) {  // grow the index
    std::vector<int> slots(step_slots_.size() * 2, -1);
    for (int k = 0; k < static_cast<int>(steps_.size()); ++k) {
      const std::uint64_t h =
          Digest().add(static_cast<std::uint64_t>(steps_[k].from)).add(steps_[k].input).value();
      std::size_t i = h & (slots.size() - 1);
      while (slots[i] >= 0) i = (i + 1) & (slots.size() - 1);
      slots[i] = k;
    }
    step_slots_.swap(slots);
  }
  return steps_.back();
}

// A live agent's digest without the forgotten rounds (computed once per state and set of rounds).
std::uint64_t Explorer::digestOf(int agent, int index, std::uint64_t forgotten) {
  Local& l = locals_[index];
  forgotten &= (l.round >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << l.round) - 1);
  if (forgotten == 0) return l.digest;
  for (const auto& [rounds, digest] : l.forgetful)
    if (rounds == forgotten) return digest;
  Agreement a(ids_[agent], agreementOptions());
  for (const Input& past : l.history) (void)feed(a, agent, past);
  l.forgetful.emplace_back(forgotten, a.stateDigest(forgotten));
  return l.forgetful.back().second;
}

}  // namespace pursuit::coordinator::testing::explorer
