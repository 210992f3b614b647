// Loose-end removal [QS11]: a particle with exactly one contact carries no load, so removing it
// cannot make the structure collapse. Visit the particles in random order, remove those with
// coordination one (updating the neighbour at once), and repeat full passes, since removals make
// new loose ends, until a pass removes nothing.
#include <algorithm>

#include "qs/experiments/sample.h"
#include "qs/rng.h"

namespace qs::prep {

std::vector<int> remove_loose_ends(const ContactGraph& graph, std::uint64_t seed,
                                   const std::function<bool(int)>& keep_going) {
  const int n = graph.nodes;
  std::vector<std::vector<int>> neighbours(n);
  std::vector<int> coordination(n, 0);
  for (const auto& [a, b] : graph.edges) {
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
    ++coordination[a];
    ++coordination[b];
  }
  for (int i = 0; i < n && i < static_cast<int>(graph.wall_contacts.size()); ++i) {
    coordination[i] += graph.wall_contacts[i];
  }
  std::vector<std::uint8_t> removed(n, 0);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i)
    order[i] = i;
  std::vector<int> out;
  Rng rng(seed);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = n; i > 1; --i) {
      std::swap(order[i - 1], order[rng.uniform_below(static_cast<std::uint32_t>(i))]);
    }
    for (int node : order) {
      if (removed[node] || coordination[node] != 1) continue;
      removed[node] = 1;
      coordination[node] = 0;
      for (int other : neighbours[node]) {
        if (!removed[other]) --coordination[other];
      }
      out.push_back(node);
      changed = true;
      if (keep_going && !keep_going(node)) return out;
    }
  }
  return out;
}

ContactGraph closed_contact_graph(const World& world) {
  ContactGraph g;
  g.nodes = static_cast<int>(world.model().disc_count());
  g.wall_contacts.assign(g.nodes, 0);
  for (const ContactMemory& c : world.state().contacts) {
    if (!is_closed(c)) continue;
    if (c.with_wall()) {
      ++g.wall_contacts[c.a];
    } else {
      g.edges.emplace_back(static_cast<int>(c.a), static_cast<int>(c.b));
    }
  }
  return g;
}

}  // namespace qs::prep
