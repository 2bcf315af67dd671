#include "pose/net/tf_graph_patch.h"

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace pose {
namespace {

struct Node {
  std::string name, op;
  std::vector<std::string> inputs;  // without ":N" suffixes; control inputs dropped
  std::string text;                 // the whole "node { ... }" block, newline-terminated
  int stride = 1;                   // spatial stride of Conv/Pool ops (1 otherwise)
};

// Strips TF tensor suffixes: "a/b:1" -> "a/b".
std::string node_of(std::string_view input) {
  auto colon = input.rfind(':');
  if (colon != std::string_view::npos && input.find('/', colon) == std::string_view::npos)
    input = input.substr(0, colon);
  return std::string(input);
}

std::optional<std::string> quoted_value(std::string_view line, std::string_view key) {
  // line is e.g. `  name: "foo"` (two-space indent: a field of the node itself).
  if (line.substr(0, 2) != "  " || line.size() < 3 || line[2] == ' ') return std::nullopt;
  line.remove_prefix(2);
  if (line.substr(0, key.size()) != key || line.substr(key.size(), 2) != ": ") return std::nullopt;
  line.remove_prefix(key.size() + 2);
  if (line.size() < 2 || line.front() != '"' || line.back() != '"') return std::nullopt;
  return std::string(line.substr(1, line.size() - 2));
}

// Reads the H stride of a "strides" attr (NHWC index 1, NCHW index 2).
int parse_stride(const std::string &block) {
  auto key = block.find("key: \"strides\"");
  if (key == std::string::npos) return 1;
  const bool nchw = block.find("s: \"NCHW\"") != std::string::npos;
  std::vector<int> values;
  std::istringstream in(block.substr(key));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    auto p = line.find_first_not_of(' ');
    if (p == std::string::npos) continue;
    std::string_view l(line);
    l.remove_prefix(p);
    if (l.substr(0, 3) == "i: ") {
      values.push_back(std::atoi(std::string(l.substr(3)).c_str()));
    } else if (l.substr(0, 3) == "key" || (l == "}" && p <= 2)) {
      break;
    }
  }
  const size_t idx = nchw ? 2 : 1;
  if (values.size() > idx && values[idx] > 0) return values[idx];
  return 1;
}

bool is_resize(const std::string &op) {
  return op == "ResizeBilinear" || op == "ResizeNearestNeighbor";
}

std::string zoom_const(const std::string &name, int value) {
  std::ostringstream s;
  s << "node {\n  name: \"" << name << "\"\n  op: \"Const\"\n"
    << "  attr {\n    key: \"dtype\"\n    value {\n      type: DT_INT32\n    }\n  }\n"
    << "  attr {\n    key: \"value\"\n    value {\n      tensor {\n        dtype: DT_INT32\n"
    << "        tensor_shape {\n        }\n        int_val: " << value
    << "\n      }\n    }\n  }\n}\n";
  return s.str();
}

}  // namespace

// Longer than 150 lines on purpose: three phases over one node list (split the
// text into blocks, each node's cumulative stride, the rewrite of the resizes),
// which share the node index and the block order; apart, they would hand five
// containers to each other.
TfGraphPatchResult patch_tf_text_graph(std::string_view graph_text) {
  TfGraphPatchResult result;
  // Split into top-level blocks: "node {" ... "}" at column 0. Anything else
  // (versions { }, library { }) is kept verbatim.
  std::vector<Node> nodes;
  std::vector<std::string> others;  // non-node top-level text, in order
  std::vector<int> order;           // >= 0: node index, < 0: -(other index) - 1
  {
    size_t pos = 0;
    std::string current;
    bool in_node = false, in_other = false;
    while (pos < graph_text.size()) {
      size_t end = graph_text.find('\n', pos);
      if (end == std::string_view::npos) end = graph_text.size();
      std::string_view line = graph_text.substr(pos, end - pos);
      pos = end + 1;
      if (!in_node && !in_other) {
        if (line.empty()) continue;
        if (line == "node {") {
          in_node = true;
        } else if (line.back() == '{') {
          in_other = true;
        } else {
          others.emplace_back(std::string(line) + "\n");
          order.push_back(-static_cast<int>(others.size()));
          continue;
        }
        current.assign(line);
        current += '\n';
        continue;
      }
      current.append(line);
      current += '\n';
      if (line == "}") {
        if (in_node) {
          Node n;
          n.text = current;
          std::istringstream in(current);
          std::string l;
          while (std::getline(in, l)) {
            if (auto v = quoted_value(l, "name"))
              n.name = *v;
            else if (auto v2 = quoted_value(l, "op"))
              n.op = *v2;
            else if (auto v3 = quoted_value(l, "input")) {
              if (!v3->empty() && (*v3)[0] != '^') n.inputs.push_back(node_of(*v3));
            }
          }
          if (n.name.empty() || n.op.empty()) {
            result.error = "graph text has a node without a name or op";
            return result;
          }
          if (n.op == "Conv2D" || n.op == "DepthwiseConv2dNative" || n.op == "MaxPool" ||
              n.op == "AvgPool")
            n.stride = parse_stride(current);
          nodes.push_back(std::move(n));
          order.push_back(static_cast<int>(nodes.size()) - 1);
        } else {
          others.push_back(current);
          order.push_back(-static_cast<int>(others.size()));
        }
        in_node = in_other = false;
        current.clear();
      }
    }
    if (in_node || in_other) {
      result.error = "graph text ends inside a block (truncated or not a TensorFlow text graph)";
      return result;
    }
  }
  if (nodes.empty()) {
    result.error = "graph text has no nodes";
    return result;
  }

  std::map<std::string, int> by_name;
  for (size_t i = 0; i < nodes.size(); ++i) by_name[nodes[i].name] = static_cast<int>(i);
  std::map<std::string, int> consumers;
  for (const Node &n : nodes)
    for (const auto &in : n.inputs) consumers[in]++;

  // Cumulative spatial stride of each node's output, relative to the input.
  // Resizes already patched divide by their zoom.
  std::map<std::string, int> zoom_of;  // patched resize -> zoom
  std::map<int, double> memo;
  std::function<double(int, int)> stride_of = [&](int idx, int depth) -> double {
    if (depth > 4096) return 1.0;  // pathological depth: give up quietly
    auto it = memo.find(idx);
    if (it != memo.end()) return it->second;
    const Node &n = nodes[idx];
    double s = 1.0;
    if (n.op == "Const" || n.op == "Placeholder") {
      s = 1.0;
    } else if (n.inputs.empty()) {
      s = 1.0;
    } else {
      double best = 0.0;
      for (const auto &in : n.inputs) {
        auto f = by_name.find(in);
        if (f == by_name.end() || nodes[f->second].op == "Const") continue;
        if (nodes[f->second].op == "Shape" || nodes[f->second].op == "StridedSlice") continue;
        best = std::max(best, stride_of(f->second, depth + 1));
        // Only the data input matters for Conv/Pool/Resize.
        if (n.stride != 1 || is_resize(n.op)) break;
      }
      s = (best > 0 ? best : 1.0) * n.stride;
      auto z = zoom_of.find(n.name);
      if (z != zoom_of.end()) s /= z->second;
    }
    memo[idx] = s;
    return s;
  };

  std::set<std::string> drop;           // Shape/StridedSlice nodes to remove
  std::map<int, std::string> new_text;  // patched resize node text
  std::string added;                    // new zoom Const nodes
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node &n = nodes[i];
    if (!is_resize(n.op) || n.inputs.size() != 2) continue;
    auto ss = by_name.find(n.inputs[1]);
    if (ss == by_name.end() || nodes[ss->second].op != "StridedSlice") continue;
    const Node &slice = nodes[ss->second];
    if (slice.inputs.empty()) continue;
    auto sh = by_name.find(slice.inputs[0]);
    if (sh == by_name.end() || nodes[sh->second].op != "Shape" || nodes[sh->second].inputs.empty())
      continue;
    const Node &shape = nodes[sh->second];
    auto data = by_name.find(n.inputs[0]);
    auto ref = by_name.find(shape.inputs[0]);
    if (data == by_name.end() || ref == by_name.end()) continue;
    memo.clear();
    const double ratio = stride_of(data->second, 0) / stride_of(ref->second, 0);
    const int zoom = static_cast<int>(std::lround(ratio));
    if (zoom < 1 || std::fabs(ratio - zoom) > 1e-6) {
      result.error = "cannot infer a whole-number upsampling factor for '" + n.name +
                     "' (stride ratio " + std::to_string(ratio) + ")";
      return result;
    }
    zoom_of[n.name] = zoom;
    const std::string zh = n.name + "/gst_pose_zoom_h", zw = n.name + "/gst_pose_zoom_w";
    added += zoom_const(zh, zoom) + zoom_const(zw, zoom);
    // Replace the size input line by the two zoom inputs.
    std::string t = n.text;
    const std::string old_line = "  input: \"" + slice.name + "\"\n";
    auto p = t.find(old_line);
    if (p == std::string::npos) {
      result.error = "unexpected text layout of node '" + n.name + "'";
      return result;
    }
    t.replace(p, old_line.size(), "  input: \"" + zh + "\"\n  input: \"" + zw + "\"\n");
    new_text[static_cast<int>(i)] = t;
    result.patched.push_back(n.name);
    result.zoom_factors.push_back(zoom);
    if (--consumers[slice.name] == 0) {
      drop.insert(slice.name);
      if (--consumers[shape.name] == 0) drop.insert(shape.name);
    }
  }

  std::string out;
  out.reserve(graph_text.size() / 2);
  out += added;
  for (int o : order) {
    if (o < 0) {
      out += others[-o - 1];
      continue;
    }
    const Node &n = nodes[o];
    if (n.op == "Const" || drop.count(n.name)) continue;
    auto nt = new_text.find(o);
    out += nt != new_text.end() ? nt->second : n.text;
  }
  result.text = std::move(out);
  result.ok = true;
  return result;
}

}  // namespace pose
