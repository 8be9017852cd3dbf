#include "nefsim/frontend/graph.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/depth_first_search.hpp>
#include <boost/graph/topological_sort.hpp>

#include "nefsim/core/errors.hpp"

namespace nefsim::frontend {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_index_t, std::size_t>>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;
using Edge = boost::graph_traits<Graph>::edge_descriptor;

// Levenshtein distance, for "did you mean" hints on misspelt names.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string known_names(const Network& net, const std::string& wanted) {
  std::vector<std::string> names;
  for (const auto& e : net.ensembles()) names.push_back(e.name());
  for (const auto& n : net.nodes()) names.push_back(n.name());
  if (names.empty()) return "the model has no ensembles or nodes";
  std::string best;
  std::size_t best_d = 3;  // only suggest close names
  std::string list;
  for (const auto& n : names) {
    list += (list.empty() ? "" : ", ") + n;
    const std::size_t d = edit_distance(n, wanted);
    if (d < best_d) best_d = d, best = n;
  }
  return (best.empty() ? "" : "did you mean '" + best + "'? ") + "known: " + list;
}

// The connection named `name` that learns (a learning rule's error input or a weights probe).
std::size_t learning_connection(const Network& net, const Endpoint& end, const std::string& where) {
  std::vector<std::size_t> matches;
  std::string learning;
  for (std::size_t c = 0; c < net.connections().size(); ++c) {
    const Connection& conn = net.connections()[c];
    if (conn.learning_rule()) learning += (learning.empty() ? "" : ", ") + conn.name();
    if (!conn.name().empty() && conn.name() == end.name) matches.push_back(c);
  }
  if (matches.size() > 1)
    throw BuildError(where + "'" + end.describe() + "': " + std::to_string(matches.size()) +
                     " connections are named '" + end.name + "'; give them distinct names");
  const std::string known =
      learning.empty() ? "no connection has a learning rule" : "learning connections: " + learning;
  if (matches.empty())
    throw BuildError(where + "'" + end.describe() + "': no connection is named '" + end.name +
                     "' (" + known + ")");
  if (!net.connections()[matches[0]].learning_rule())
    throw BuildError(where + "'" + end.describe() + "': connection '" + end.name +
                     "' has no learning rule (give it learning_rule: {pes: {...}}; " + known + ")");
  return matches[0];
}

ResolvedEnd resolve(const Network& net, const Endpoint& end, bool as_post,
                    const std::string& where) {
  ResolvedEnd r;
  r.kind = end.kind;
  bool found = false;
  if (end.kind == Endpoint::Kind::learning_rule || end.kind == Endpoint::Kind::connection) {
    if (end.kind == Endpoint::Kind::learning_rule && !as_post)
      throw BuildError(where + "'" + end.describe() +
                       "' is an error input; it can only be a connection's post");
    if (end.kind == Endpoint::Kind::connection && as_post)
      throw BuildError(where + "'" + end.describe() +
                       "' is a connection; to send it an error, connect to '" + end.name +
                       ".learning_rule'");
    r.index = learning_connection(net, end, where);
    const Connection& learned = net.connections()[r.index];
    const std::string at = learned.location().prefix() + "connection '" + learned.label() + "': ";
    const ResolvedEnd pre = resolve(net, learned.pre(), false, at + "pre ");
    const ResolvedEnd post = resolve(net, learned.post(), true, at + "post ");
    const LearningRule& rule = *learned.learning_rule();
    if (const char* end_name = learning_ends_problem(rule, pre.kind, post.kind))
      throw BuildError(at + learning_ends_message(rule, end_name, learned.pre(), learned.post()));
    if (post.kind == Endpoint::Kind::learning_rule)
      throw BuildError(at + "a learning connection cannot itself feed a learning rule");
    if (end.kind == Endpoint::Kind::learning_rule && !takes_error(rule))
      throw BuildError(where + "'" + end.describe() + "': connection '" + end.name +
                       "' learns with " + rule_name(rule) +
                       ", which takes no error (only PES and Voja have an input)");
    // The error has the learned output's size; a weights probe records post x pre neurons
    // (all of a decoded pre's, the slice of a pre of neurons).
    // Voja's learning signal is a scalar, and its probe records the post's scaled encoders.
    r.full_size = post.indices.size();
    if (end.kind == Endpoint::Kind::connection) {
      if (!end.slice.all())
        throw BuildError(where + "a weights probe records the whole matrix; remove the slice");
      if (learns_encoders(rule)) r.full_size *= net.ensembles()[post.index].n_neurons();
      else
        r.full_size *= pre.kind == Endpoint::Kind::ensemble ? net.ensembles()[pre.index].n_neurons()
                                                            : pre.indices.size();
    } else if (learns_encoders(rule)) {
      r.full_size = 1;
    }
    found = true;
  }
  if (const auto i = found ? std::nullopt : net.ensemble_index(end.name)) {
    const Ensemble& e = net.ensembles()[*i];
    found = true;
    r.index = *i;
    if (end.kind == Endpoint::Kind::node)
      r.kind = Endpoint::Kind::ensemble;  // a name resolves to whatever it names
    r.full_size = r.kind == Endpoint::Kind::neurons ? e.n_neurons() : e.dimensions();
  }
  if (const auto i = found ? std::nullopt : net.node_index(end.name)) {
    const Node& n = net.nodes()[*i];
    found = true;
    if (end.kind == Endpoint::Kind::neurons)
      throw BuildError(where + "'" + end.describe() + "': '" + n.name() +
                       "' is a node and has no neurons");
    r.kind = Endpoint::Kind::node;
    r.index = *i;
    r.full_size = as_post ? n.size_in() : n.size_out();
  }
  if (!found)
    throw BuildError(where + "unknown object '" + end.name + "' (" + known_names(net, end.name) +
                     ")");
  if (end.slice.all()) {
    r.indices.resize(r.full_size);
    for (std::size_t i = 0; i < r.full_size; ++i) r.indices[i] = i;
  } else {
    // Checked before a range is expanded, so that its size is that of the object.
    if (const std::size_t last = end.slice.last(); last >= r.full_size)
      throw BuildError(where + "'" + end.describe() + "': index " + std::to_string(last) +
                       " is out of range for size " + std::to_string(r.full_size));
    r.indices = end.slice.expand();
  }
  return r;
}

std::size_t unit_vertex(const Network& net, const ResolvedEnd& r) {
  return r.kind == Endpoint::Kind::node ? net.ensembles().size() + r.index : r.index;
}

// The unit that reads a connection's value: its post's, or for an error into a learning rule
// the learning connection's pre ensemble. The rule reads its error at the step's end, but an
// error loop without a synapse through the learning connection is still refused as an
// algebraic loop (its value would be this step's output of its own learning).
std::size_t reader_vertex(const Network& net, const ResolvedEnd& post) {
  if (post.kind != Endpoint::Kind::learning_rule) return unit_vertex(net, post);
  return unit_vertex(net, resolve(net, net.connections()[post.index].pre(), false, ""));
}

std::string unit_name(const Network& net, std::size_t v) {
  return v < net.ensembles().size() ? net.ensembles()[v].name()
                                    : net.nodes()[v - net.ensembles().size()].name();
}

// Records the DFS tree and the first back edge, which closes a cycle.
struct CycleFinder : boost::dfs_visitor<> {
  std::vector<Vertex>* parent;
  std::vector<std::size_t>* parent_edge;
  std::optional<Edge>* back;
  void tree_edge(Edge e, const Graph& g) {
    (*parent)[boost::target(e, g)] = boost::source(e, g);
    (*parent_edge)[boost::target(e, g)] = boost::get(boost::edge_index, g, e);
  }
  void back_edge(Edge e, const Graph&) {
    if (!*back) *back = e;
  }
};

// A learning connection needs a name (its error's address) and ends its rule can learn.
void check_learning(const Connection& conn, const ResolvedEnd& pre, const ResolvedEnd& post,
                    const std::string& where) {
  if (!conn.learning_rule()) return;
  if (conn.name().empty())
    throw BuildError(
        where + "a learning connection needs a name (its error arrives at '<name>.learning_rule')");
  const LearningRule& rule = *conn.learning_rule();
  if (const char* end = learning_ends_problem(rule, pre.kind, post.kind))
    throw BuildError(where + learning_ends_message(rule, end, conn.pre(), conn.post()));
  if (learns_encoders(rule) && !conn.post().slice.all())
    throw BuildError(where +
                     "Voja learns all of the post ensemble's encoders; remove the post "
                     "slice ('" +
                     conn.post().describe() + "')");
}

// A connection's ends resolved, and its kinds and sizes checked: pre slice -> function ->
// transform -> post slice. Returns the values after the pre slice and function (mid).
std::size_t check_connection(const Network& net, const Connection& conn, const std::string& where,
                             ResolvedEnd& pre, ResolvedEnd& post) {
  pre = resolve(net, conn.pre(), false, where + "pre ");
  post = resolve(net, conn.post(), true, where + "post ");
  if (pre.kind == Endpoint::Kind::neurons && !conn.function().empty())
    throw BuildError(where + "a function needs a decoded value; it cannot apply to '" +
                     conn.pre().describe() + "'");
  if (post.kind == Endpoint::Kind::node && post.full_size == 0)
    throw BuildError(where + "node '" + conn.post().name +
                     "' takes no input (size_in 0); give it size_in or connect elsewhere");
  if (pre.kind == Endpoint::Kind::node && pre.full_size == 0)
    throw BuildError(where + "node '" + conn.pre().name + "' has no output (size_out 0)");

  std::size_t mid = pre.indices.size();
  // An expression's x[i] are checked here, where the pre's size is known.
  if (!conn.function().empty()) try {
      mid = conn.function().size_out(mid);
    } catch (const ValidationError& e) {
      throw BuildError(where + "function '" + conn.function().name + "': " + e.message());
    }
  const Transform& t = conn.transform();
  // Random connectivity joins neurons: its pairs are of neurons, and a decoded value or a
  // node's output has no neurons to pair. Its shape is that of the ends.
  const bool random = t.kind == Transform::Kind::random_sparse;
  if (random && (pre.kind != Endpoint::Kind::neurons || post.kind != Endpoint::Kind::neurons))
    throw BuildError(where +
                     "transform random_sparse pairs neurons, so pre and post must be "
                     "'.neurons' ends (got '" +
                     conn.pre().describe() + "' -> '" + conn.post().describe() + "')");
  const auto t_in = t.size_in(), t_out = t.size_out();
  const std::size_t in_expected = t_in.value_or(mid);
  const std::size_t out_size = random ? post.indices.size() : t_out.value_or(mid);
  if (in_expected != mid)
    throw BuildError(
        where + "transform " + t.describe() + " takes " + std::to_string(in_expected) +
        " inputs but pre '" + conn.pre().describe() + "'" +
        (conn.function().empty() ? "" : " through function '" + conn.function().name + "'") +
        " gives " + std::to_string(mid));
  if (out_size != post.indices.size())
    throw BuildError(where + "dimension mismatch: the connection gives " +
                     std::to_string(out_size) + " values but post '" + conn.post().describe() +
                     "' takes " + std::to_string(post.indices.size()) +
                     " (set a transform of shape " + std::to_string(post.indices.size()) + "x" +
                     std::to_string(mid) + ", or slice pre or post)");

  if (pre.kind == Endpoint::Kind::learning_rule || pre.kind == Endpoint::Kind::connection)
    throw BuildError(where + "pre '" + conn.pre().describe() +
                     "' is not a value a connection can read");
  check_learning(conn, pre, post, where);
  return mid;
}

// A probe's target resolved; a target that names another kind of object than the probe was
// made for has its attribute checked again.
ResolvedEnd check_probe(const Network& net, const Probe& p) {
  const std::string where = p.location().prefix() + "probe '" + p.name() + "': target ";
  const Endpoint& target = p.target();
  ResolvedEnd r = resolve(net, target, false, where);
  if (r.kind != target.kind) {
    Probe check(p.name(), Endpoint{r.kind, target.name, target.slice});
    try {
      check.attr(p.attr());
    } catch (const ValidationError& e) {
      throw BuildError(p.location().prefix() + e.what());
    }
  }
  return r;
}

// A connection without synapse or delay must be computed before its reader in the same step,
// unless its post is a node without direct feedthrough.
bool orders(const Network& net, const Connection& conn, const ResolvedEnd& post) {
  return conn.synapse().is_none() && conn.delay_steps() == 0 &&
         !(post.kind == Endpoint::Kind::node &&
           !net.nodes()[post.index].model()->direct_feedthrough());
}

// A cycle of ordering edges (an algebraic loop) is refused, naming its connections.
void refuse_algebraic_loops(const Network& net, const Graph& g,
                            const std::vector<ResolvedEnd>& posts) {
  const std::size_t n_units = boost::num_vertices(g);
  std::vector<Vertex> parent(n_units);
  std::vector<std::size_t> parent_edge(n_units);
  std::optional<Edge> back;
  CycleFinder finder;
  finder.parent = &parent;
  finder.parent_edge = &parent_edge;
  finder.back = &back;
  std::vector<boost::default_color_type> colors(n_units);
  boost::depth_first_search(g, boost::visitor(finder).color_map(boost::make_iterator_property_map(
                                   colors.begin(), boost::get(boost::vertex_index, g))));
  if (!back) return;
  const Vertex from = boost::source(*back, g), to = boost::target(*back, g);
  std::vector<std::size_t> edges{boost::get(boost::edge_index, g, *back)};
  for (Vertex v = from; v != to; v = parent[v]) edges.push_back(parent_edge[v]);
  std::reverse(edges.begin(), edges.end());
  std::string cycle = unit_name(net, to), conns;
  for (std::size_t e : edges) {
    const Connection& c = net.connections()[e];
    cycle += " -> " + unit_name(net, reader_vertex(net, posts[e]));
    conns += (conns.empty() ? "'" : ", '") + c.label() + "'";
  }
  const Connection& first = net.connections()[edges.front()];
  throw BuildError(
      first.location().prefix() + "algebraic loop " + cycle + ": connections " + conns +
      " have no synapse and no delay, so each needs the others' value in the same step; "
      "give one of them a synapse or delay_steps >= 1");
}

// The units in an order in which every ordering edge's source comes before its reader.
std::vector<BuiltModel::Unit> evaluation_order(const Network& net, const Graph& g) {
  std::vector<Vertex> reversed;
  boost::topological_sort(g, std::back_inserter(reversed));
  std::vector<BuiltModel::Unit> order;
  for (auto it = reversed.rbegin(); it != reversed.rend(); ++it) {
    const std::size_t v = *it;
    if (v < net.ensembles().size()) order.push_back({BuiltModel::Unit::Kind::ensemble, v});
    else order.push_back({BuiltModel::Unit::Kind::node, v - net.ensembles().size()});
  }
  return order;
}

}  // namespace

GraphCheck check_graph(const Network& net) {
  GraphCheck out;
  Graph g(net.ensembles().size() + net.nodes().size());
  for (std::size_t c = 0; c < net.connections().size(); ++c) {
    const Connection& conn = net.connections()[c];
    const std::string where = conn.location().prefix() + "connection '" + conn.label() + "': ";
    ResolvedEnd pre, post;
    out.mid.push_back(check_connection(net, conn, where, pre, post));
    if (orders(net, conn, post))
      boost::add_edge(unit_vertex(net, pre), reader_vertex(net, post), c, g);
    out.pre.push_back(std::move(pre));
    out.post.push_back(std::move(post));
  }
  for (const Probe& p : net.probes()) out.probe.push_back(check_probe(net, p));
  refuse_algebraic_loops(net, g, out.post);
  out.order = evaluation_order(net, g);
  return out;
}

}  // namespace nefsim::frontend
