// OpenVINO IR v10/v11 -> pose::net::Graph (see openvino_ir.h). The operation
// semantics follow OpenVINO's published opset specifications.
#include "pose/net/openvino_ir.h"

#include "pose/io/regular_file.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace pose::net {
namespace {

constexpr std::uint64_t kMaxXmlBytes = std::uint64_t{64} << 20;
constexpr std::uint64_t kMaxBinBytes = std::uint64_t{2} << 30;
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 29;

struct IrError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Port {
  int id = -1;
  std::vector<std::int64_t> dims;
};

struct Layer {
  int id = -1;
  std::string name, type, version;
  std::map<std::string, std::string> data;
  std::vector<Port> inputs, outputs;
};

struct Edge {
  int from_layer, from_port, to_layer, to_port;
};

// A constant tensor, evaluated at load.
struct Tensor {
  std::vector<std::int64_t> shape;
  std::vector<float> data;
  bool integer = false;  // integer values read from an integer type (weights before dequantisation)
  bool dequantized = false;  // computed by a FakeQuantize from integer values
};

// What an IR layer output holds: a constant, or a Graph node's value (with
// the FakeQuantize range applied to it on the way, if any).
struct Value {
  bool is_const = false;
  Tensor constant;
  int node = -1;
  QuantRange range;
};

std::string attr(xmlNode *n, const char *name) {
  xmlChar *v = xmlGetProp(n, reinterpret_cast<const xmlChar *>(name));
  if (!v) return {};
  std::string s(reinterpret_cast<const char *>(v));
  xmlFree(v);
  return s;
}

bool is_element(xmlNode *n, const char *name) {
  return n && n->type == XML_ELEMENT_NODE &&
         std::strcmp(reinterpret_cast<const char *>(n->name), name) == 0;
}

xmlNode *child(xmlNode *n, const char *name) {
  for (xmlNode *c = n ? n->children : nullptr; c; c = c->next)
    if (is_element(c, name)) return c;
  return nullptr;
}

std::string text_of(xmlNode *n) {
  xmlChar *t = xmlNodeGetContent(n);
  if (!t) return {};
  std::string s(reinterpret_cast<const char *>(t));
  xmlFree(t);
  return s;
}

// *out_of_range (optional): the text is an integer, only too large for 64
// bits, so a message can say that rather than "not an integer".
bool parse_int64(const std::string &s, std::int64_t *out, bool *out_of_range = nullptr) {
  if (out_of_range) *out_of_range = false;
  size_t b = s.find_first_not_of(" \t\n\r");
  size_t e = s.find_last_not_of(" \t\n\r");
  if (b == std::string::npos) return false;
  const std::string t = s.substr(b, e - b + 1);
  errno = 0;
  char *end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size()) return false;
  if (errno == ERANGE) {
    if (out_of_range) *out_of_range = true;
    return false;
  }
  if (errno) return false;
  *out = v;
  return true;
}

// The supported element types and their sizes.
std::size_t element_size(const std::string &type) {
  if (type == "f32" || type == "i32") return 4;
  if (type == "f16") return 2;
  if (type == "u8" || type == "i8") return 1;
  if (type == "i64") return 8;
  return 0;
}

bool is_float_type(const std::string &t) { return t == "f16" || t == "f32"; }

class Reader {
 public:
  Reader(const std::string &xml, const std::vector<std::uint8_t> &bin, std::string xml_label,
         std::string bin_label)
      : xml_(xml), bin_(bin), xml_label_(std::move(xml_label)), bin_label_(std::move(bin_label)) {}

  void run(Graph *graph, OpenVinoIrInfo *info);

 private:
  [[noreturn]] void fail(const std::string &what) const {
    throw IrError("'" + xml_label_ + "': " + what);
  }
  [[noreturn]] void fail(const Layer &l, const std::string &what) const {
    throw IrError("'" + xml_label_ + "': layer '" + l.name + "' (id " + std::to_string(l.id) +
                  ", " + l.type + "): " + what);
  }
  void parse_xml();
  std::vector<int> topological_order() const;
  void import_layer(const Layer &l);

  // Attribute helpers (from <data>).
  bool has(const Layer &l, const std::string &key) const { return l.data.count(key) > 0; }
  std::string str(const Layer &l, const std::string &key, const std::string &fallback) const;
  std::vector<std::int64_t> ints(const Layer &l, const std::string &key,
                                 std::vector<std::int64_t> fallback, bool required) const;
  float real(const Layer &l, const std::string &key, float fallback, bool required) const;

  const Value &input(const Layer &l, size_t index) const;
  size_t input_count(const Layer &l) const;
  const Value &activation_input(const Layer &l, size_t index) const;
  const Tensor &const_input(const Layer &l, size_t index, const char *what) const;
  void set_output(const Layer &l, Value v);
  int channels_of(int node) const { return graph_.nodes[node].channels; }

  // Makes `v`'s range part of its producer (for consumers other than a
  // convolution), returns the node.
  int materialize(const Layer &l, const Value &v);
  // A raw (unquantised) read of a node's value.
  int raw(const Layer &l, const Value &v) {
    if (graph_.nodes[v.node].output_range.valid)
      fail(l, "reads the value of '" + graph_.nodes[v.node].name +
                  "' unquantised, another layer reads it quantised; this mix is not supported");
    raw_read_.insert(v.node);
    return v.node;
  }
  // True when the layer may change v's node in place: nothing else reads it.
  bool can_fold_into(const Layer &l, const Value &v) const;

  void parameter(const Layer &l);
  void constant(const Layer &l);
  void convert(const Layer &l);
  void reshape(const Layer &l);
  void fake_quantize(const Layer &l);
  void convolution(const Layer &l, bool grouped);
  void arithmetic(const Layer &l);
  void activation(const Layer &l);
  void concat(const Layer &l);
  void interpolate(const Layer &l);
  void pooling(const Layer &l, bool max);
  void window_attrs(const Layer &l, Node &n, int k_h, int k_w);

  // Per-channel (or scalar) values of a constant that broadcasts against an
  // NCHW value with `channels` channels; empty on failure.
  std::vector<float> per_channel(const Tensor &t, int channels) const;

  const std::string &xml_;
  const std::vector<std::uint8_t> &bin_;
  std::string xml_label_, bin_label_;
  int version_ = 0;
  std::string net_name_;
  std::vector<Layer> layers_;
  std::map<int, size_t> layer_index_;
  std::vector<Edge> edges_;
  std::map<std::pair<int, int>, std::pair<int, int>> source_of_;  // (to layer, port) -> from
  std::map<std::pair<int, int>, int> consumer_count_;             // (from layer, port) -> n
  std::map<std::pair<int, int>, Value> values_;
  std::vector<std::pair<std::string, int>> results_;  // name, node
  std::set<int> raw_read_;
  Graph graph_;
  OpenVinoIrInfo info_;
};

std::string Reader::str(const Layer &l, const std::string &key, const std::string &fallback) const {
  auto it = l.data.find(key);
  return it == l.data.end() ? fallback : it->second;
}

std::vector<std::int64_t> Reader::ints(const Layer &l, const std::string &key,
                                       std::vector<std::int64_t> fallback, bool required) const {
  auto it = l.data.find(key);
  if (it == l.data.end()) {
    if (required) fail(l, "the attribute '" + key + "' is missing");
    return fallback;
  }
  std::vector<std::int64_t> out;
  const std::string &s = it->second;
  if (s.find_first_not_of(" \t") == std::string::npos) return out;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    std::int64_t v;
    bool too_large = false;
    const std::string item =
        s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!parse_int64(item, &v, &too_large)) {
      if (too_large)
        fail(l, "the attribute " + key + "=\"" + s + "\" holds " + item +
                    ", beyond the 64-bit integer range (at most 9223372036854775807 in "
                    "magnitude)");
      fail(l, "the attribute " + key + "=\"" + s + "\" is not a list of integers");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

float Reader::real(const Layer &l, const std::string &key, float fallback, bool required) const {
  auto it = l.data.find(key);
  if (it == l.data.end()) {
    if (required) fail(l, "the attribute '" + key + "' is missing");
    return fallback;
  }
  errno = 0;
  char *end = nullptr;
  const float v = std::strtof(it->second.c_str(), &end);
  if (errno || end == it->second.c_str() || *end != '\0' || !std::isfinite(v))
    fail(l, "the attribute " + key + "=\"" + it->second + "\" is not a finite number");
  return v;
}

void Reader::parse_xml() {
  if (xml_.size() > kMaxXmlBytes)
    fail("the XML is " + std::to_string(xml_.size()) + " bytes; at most " +
         std::to_string(kMaxXmlBytes) + " are read");
  // No network, no DTD loading, no entity substitution (XML_PARSE_NOENT is
  // not given), errors collected rather than printed.
  const int options = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
  std::unique_ptr<xmlDoc, void (*)(xmlDoc *)> doc(
      xmlReadMemory(xml_.data(), static_cast<int>(xml_.size()), nullptr, nullptr, options),
      xmlFreeDoc);
  if (!doc) {
    const xmlError *e = xmlGetLastError();
    std::string msg = e && e->message ? e->message : "unknown error";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    fail("not well-formed XML (line " + std::to_string(e ? e->line : 0) + ": " + msg + ")");
  }
  if (doc->intSubset || doc->extSubset)
    fail(
        "the XML has a document type declaration; OpenVINO IR files have none, and it is "
        "refused (entities are not expanded)");
  xmlNode *root = xmlDocGetRootElement(doc.get());
  if (!is_element(root, "net"))
    fail("not an OpenVINO IR: the root element is <" +
         std::string(root ? reinterpret_cast<const char *>(root->name) : "") + ">, not <net>");
  std::int64_t version = 0;
  if (!parse_int64(attr(root, "version"), &version))
    fail("not an OpenVINO IR: <net> has no version attribute");
  if (version != 10 && version != 11)
    fail("OpenVINO IR version " + std::to_string(version) +
         " is not supported (versions 10 and 11 are)");
  version_ = static_cast<int>(version);
  net_name_ = attr(root, "name");
  xmlNode *layers = child(root, "layers");
  if (!layers) fail("not an OpenVINO IR: <net> has no <layers>");
  auto parse_ports = [&](xmlNode *parent, std::vector<Port> *ports, const Layer &l) {
    for (xmlNode *p = parent ? parent->children : nullptr; p; p = p->next) {
      if (!is_element(p, "port")) continue;
      Port port;
      std::int64_t id;
      if (!parse_int64(attr(p, "id"), &id)) fail(l, "a <port> without a numeric id");
      port.id = static_cast<int>(id);
      for (xmlNode *d = p->children; d; d = d->next) {
        if (!is_element(d, "dim")) continue;
        std::int64_t v;
        if (!parse_int64(text_of(d), &v))
          fail(l, "port " + std::to_string(id) + " has a non-numeric <dim>");
        port.dims.push_back(v);
      }
      ports->push_back(port);
    }
  };
  for (xmlNode *n = layers->children; n; n = n->next) {
    if (!is_element(n, "layer")) continue;
    Layer l;
    std::int64_t id;
    l.name = attr(n, "name");
    l.type = attr(n, "type");
    l.version = attr(n, "version");
    if (!parse_int64(attr(n, "id"), &id) || id < 0 || id > std::numeric_limits<int>::max())
      fail("layer '" + l.name + "' has no valid id");
    l.id = static_cast<int>(id);
    if (l.type.empty()) fail(l, "the layer has no type");
    if (layer_index_.count(l.id)) fail(l, "a second layer with id " + std::to_string(l.id));
    if (xmlNode *d = child(n, "data"))
      for (xmlAttr *a = d->properties; a; a = a->next) {
        const std::string key = reinterpret_cast<const char *>(a->name);
        l.data[key] = attr(d, key.c_str());
      }
    parse_ports(child(n, "input"), &l.inputs, l);
    parse_ports(child(n, "output"), &l.outputs, l);
    layer_index_[l.id] = layers_.size();
    layers_.push_back(std::move(l));
  }
  if (layers_.empty()) fail("not an OpenVINO IR: <layers> is empty");
  xmlNode *edges = child(root, "edges");
  if (!edges) fail("not an OpenVINO IR: <net> has no <edges>");
  for (xmlNode *e = edges->children; e; e = e->next) {
    if (!is_element(e, "edge")) continue;
    std::int64_t v[4];
    const char *keys[] = {"from-layer", "from-port", "to-layer", "to-port"};
    for (int i = 0; i < 4; ++i)
      if (!parse_int64(attr(e, keys[i]), &v[i]) || v[i] < 0 ||
          v[i] > std::numeric_limits<int>::max())
        fail("an <edge> with a missing or invalid " + std::string(keys[i]));
    Edge edge{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
              static_cast<int>(v[3])};
    for (int lid : {edge.from_layer, edge.to_layer})
      if (!layer_index_.count(lid))
        fail("an <edge> refers to layer " + std::to_string(lid) + ", which does not exist");
    const auto to = std::make_pair(edge.to_layer, edge.to_port);
    if (source_of_.count(to))
      fail(layers_[layer_index_[edge.to_layer]],
           "input port " + std::to_string(edge.to_port) + " has two incoming edges");
    source_of_[to] = {edge.from_layer, edge.from_port};
    ++consumer_count_[{edge.from_layer, edge.from_port}];
    edges_.push_back(edge);
  }
}

std::vector<int> Reader::topological_order() const {
  std::vector<int> pending(layers_.size(), 0);
  std::vector<std::vector<size_t>> next(layers_.size());
  for (const Edge &e : edges_) {
    const size_t from = layer_index_.at(e.from_layer), to = layer_index_.at(e.to_layer);
    ++pending[to];
    next[from].push_back(to);
  }
  // Kahn's algorithm, in file order among the ready layers.
  std::set<size_t> ready;
  for (size_t i = 0; i < layers_.size(); ++i)
    if (pending[i] == 0) ready.insert(i);
  std::vector<int> order;
  while (!ready.empty()) {
    const size_t i = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(static_cast<int>(i));
    for (size_t j : next[i])
      if (--pending[j] == 0) ready.insert(j);
  }
  if (order.size() != layers_.size()) {
    for (size_t i = 0; i < layers_.size(); ++i)
      if (pending[i] > 0) fail(layers_[i], "the graph has a cycle through this layer");
  }
  return order;
}

size_t Reader::input_count(const Layer &l) const {
  size_t n = 0;
  for (const Port &p : l.inputs)
    if (source_of_.count({l.id, p.id})) ++n;
  return n;
}

const Value &Reader::input(const Layer &l, size_t index) const {
  if (index >= l.inputs.size())
    fail(l, "needs at least " + std::to_string(index + 1) + " inputs, the layer declares " +
                std::to_string(l.inputs.size()));
  const int port = l.inputs[index].id;
  auto src = source_of_.find({l.id, port});
  if (src == source_of_.end()) fail(l, "input port " + std::to_string(port) + " is not connected");
  auto v = values_.find(src->second);
  if (v == values_.end())
    fail(l, "input port " + std::to_string(port) + " reads port " +
                std::to_string(src->second.second) + " of layer " +
                std::to_string(src->second.first) + ", which produces no value");
  return v->second;
}

const Value &Reader::activation_input(const Layer &l, size_t index) const {
  const Value &v = input(l, index);
  if (v.is_const)
    fail(l, "input " + std::to_string(index) + " is a constant; a computed value is expected");
  return v;
}

const Tensor &Reader::const_input(const Layer &l, size_t index, const char *what) const {
  const Value &v = input(l, index);
  if (!v.is_const)
    fail(l,
         std::string("the ") + what + " (input " + std::to_string(index) + ") must be a constant");
  return v.constant;
}

void Reader::set_output(const Layer &l, Value v) {
  if (l.outputs.empty()) fail(l, "the layer declares no output port");
  values_[{l.id, l.outputs[0].id}] = std::move(v);
}

int Reader::materialize(const Layer &l, const Value &v) {
  if (!v.range.valid) return raw(l, v);
  Node &n = graph_.nodes[v.node];
  if (n.op == OpKind::kInput)
    fail(l, "a FakeQuantize directly on the network input is only supported before a convolution");
  if (n.output_range.valid && !same_range(n.output_range, v.range))
    fail(l, "the value of '" + n.name + "' is quantised with two different ranges");
  if (raw_read_.count(v.node))
    fail(l,
         "the value of '" + n.name + "' is read both quantised and not; this mix is not supported");
  n.output_range = v.range;
  return v.node;
}

bool Reader::can_fold_into(const Layer &l, const Value &v) const {
  (void)l;
  if (v.range.valid) return false;
  const Node &n = graph_.nodes[v.node];
  if (n.output_range.valid || n.activation.kind != ActivationKind::kNone) return false;
  if (raw_read_.count(v.node)) return false;
  // The value must have this layer as its only reader.
  auto src = source_of_.find({l.id, l.inputs[0].id});
  for (size_t i = 0; i < l.inputs.size(); ++i) {
    auto s = source_of_.find({l.id, l.inputs[i].id});
    if (s != source_of_.end() && !values_.at(s->second).is_const) src = s;
  }
  return consumer_count_.at(src->second) == 1;
}

void Reader::parameter(const Layer &l) {
  if (!graph_.nodes.empty()) fail(l, "a second Parameter; networks with one input are supported");
  std::vector<std::int64_t> shape = ints(l, "shape", {}, false);
  if (shape.empty() && !l.outputs.empty()) shape = l.outputs[0].dims;
  const std::string type = str(l, "element_type", "f32");
  if (!is_float_type(type) && type != "u8" && type != "i8")
    fail(l, "the input element type '" + type + "' is not supported (f16, f32, u8, i8)");
  if (shape.size() != 4 || shape[0] != 1 || shape[1] <= 0 || shape[1] > 4)
    fail(l, "the input must be 1 x C x H x W with 1 to 4 channels");
  Node n;
  n.op = OpKind::kInput;
  n.name = l.name;
  n.channels = static_cast<int>(shape[1]);
  if (shape[2] > 0 && shape[3] > 0 && shape[2] < 100000 && shape[3] < 100000) {
    graph_.native_height = static_cast<int>(shape[2]);
    graph_.native_width = static_cast<int>(shape[3]);
  }
  Value v;
  v.node = graph_.add(n);
  set_output(l, v);
}

void Reader::constant(const Layer &l) {
  const std::string type = str(l, "element_type", "");
  const std::size_t esize = element_size(type);
  if (esize == 0)
    fail(l, "element type '" + type + "' is not supported (f16, f32, u8, i8, i32, i64)");
  Tensor t;
  t.shape = ints(l, "shape", {}, false);
  if (!has(l, "shape") && !l.outputs.empty()) t.shape = l.outputs[0].dims;
  std::uint64_t count = 1;
  for (std::int64_t d : t.shape) {
    if (d < 0) fail(l, "a negative dimension in the constant's shape");
    count *= static_cast<std::uint64_t>(d);
    if (count > kMaxElements) fail(l, "the constant is too large");
  }
  const std::vector<std::int64_t> off = ints(l, "offset", {}, true);
  const std::vector<std::int64_t> size = ints(l, "size", {}, true);
  if (off.size() != 1 || size.size() != 1 || off[0] < 0 || size[0] < 0)
    fail(l, "invalid offset or size");
  const std::uint64_t offset = static_cast<std::uint64_t>(off[0]);
  const std::uint64_t bytes = static_cast<std::uint64_t>(size[0]);
  if (bytes != count * esize)
    fail(l, "size=" + std::to_string(bytes) + " bytes, but " + std::to_string(count) + " " + type +
                " values need " + std::to_string(count * esize));
  if (offset > bin_.size() || bytes > bin_.size() - offset)
    fail(l, "its data (offset " + std::to_string(offset) + ", " + std::to_string(bytes) +
                " bytes) lies past the end of '" + bin_label_ + "' (" +
                std::to_string(bin_.size()) +
                " bytes): the .bin does not belong to this .xml or is truncated");
  const std::uint8_t *p = bin_.data() + offset;
  t.data.resize(count);
  t.integer = !is_float_type(type);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint8_t *e = p + i * esize;
    float v = 0;
    if (type == "f32") {
      std::memcpy(&v, e, 4);
    } else if (type == "f16") {
      std::uint16_t h;
      std::memcpy(&h, e, 2);
      v = static_cast<float>(cv::float16_t::fromBits(h));
    } else if (type == "u8") {
      v = *e;
    } else if (type == "i8") {
      v = static_cast<std::int8_t>(*e);
    } else if (type == "i32") {
      std::int32_t x;
      std::memcpy(&x, e, 4);
      v = static_cast<float>(x);
    } else {
      std::int64_t x;
      std::memcpy(&x, e, 8);
      v = static_cast<float>(x);
    }
    if (!std::isfinite(v))
      fail(l, "the constant holds a non-finite value at element " + std::to_string(i));
    t.data[i] = v;
  }
  Value val;
  val.is_const = true;
  val.constant = std::move(t);
  set_output(l, std::move(val));
}

void Reader::convert(const Layer &l) {
  const std::string to = str(l, "destination_type", "");
  const Value &in = input(l, 0);
  if (in.is_const) {
    Value v = in;
    // `integer` stays: u8 weights converted to f16 are still the integer
    // values the FakeQuantize after them dequantises.
    if (is_float_type(to)) {
    } else if (element_size(to) != 0) {
      for (float &x : v.constant.data) x = std::trunc(x);
      v.constant.integer = true;
    } else {
      fail(l, "conversion to '" + to + "' is not supported");
    }
    set_output(l, std::move(v));
    return;
  }
  if (!is_float_type(to))
    fail(l, "converting a computed value to '" + to + "' is not supported (only to f16/f32)");
  set_output(l, in);  // float engines compute in f32 either way
}

void Reader::reshape(const Layer &l) {
  const Value &in = input(l, 0);
  if (!in.is_const)
    fail(l,
         "Reshape of a computed value is not supported (only of constants, such as the "
         "weights of a GroupConvolution)");
  const Tensor &shape = const_input(l, 1, "target shape");
  const bool special_zero =
      str(l, "special_zero", "false") == "true" || str(l, "special_zero", "false") == "True";
  std::vector<std::int64_t> out;
  int infer = -1;
  std::uint64_t known = 1;
  for (size_t i = 0; i < shape.data.size(); ++i) {
    std::int64_t d = static_cast<std::int64_t>(shape.data[i]);
    if (d == 0 && special_zero) {
      if (i >= in.constant.shape.size()) fail(l, "special_zero copies a dimension the input lacks");
      d = in.constant.shape[i];
    }
    if (d == -1) {
      if (infer >= 0) fail(l, "two -1 dimensions in the target shape");
      infer = static_cast<int>(i);
      out.push_back(1);
      continue;
    }
    if (d < 0) fail(l, "a negative dimension in the target shape");
    known *= static_cast<std::uint64_t>(d);
    out.push_back(d);
  }
  const std::uint64_t total = in.constant.data.size();
  if (infer >= 0) {
    if (known == 0 || total % known) fail(l, "the target shape does not divide the input");
    out[infer] = static_cast<std::int64_t>(total / known);
    known = total;
  }
  if (known != total)
    fail(l,
         "reshaping " + std::to_string(total) + " values to a shape of " + std::to_string(known));
  Value v = in;
  v.constant.shape = out;
  set_output(l, std::move(v));
}

// NumPy broadcasting of `b` against a's shape; returns, for each element of
// a, the index into b; empty when b does not broadcast to a's shape.
std::vector<size_t> broadcast_index(const std::vector<std::int64_t> &a_shape,
                                    const std::vector<std::int64_t> &b_shape, size_t a_count,
                                    bool *ok) {
  *ok = false;
  if (b_shape.size() > a_shape.size()) {
    // Leading ones of b are fine.
    for (size_t i = 0; i < b_shape.size() - a_shape.size(); ++i)
      if (b_shape[i] != 1) return {};
  }
  const size_t rank = a_shape.size();
  std::vector<std::int64_t> bs(rank, 1);
  for (size_t i = 0; i < std::min(rank, b_shape.size()); ++i)
    bs[rank - 1 - i] = b_shape[b_shape.size() - 1 - i];
  for (size_t i = 0; i < rank; ++i)
    if (bs[i] != 1 && bs[i] != a_shape[i]) return {};
  std::vector<size_t> index(a_count);
  std::vector<std::int64_t> pos(rank, 0);
  for (size_t k = 0; k < a_count; ++k) {
    size_t bi = 0;
    for (size_t i = 0; i < rank; ++i) bi = bi * bs[i] + (bs[i] == 1 ? 0 : pos[i]);
    index[k] = bi;
    for (size_t i = rank; i-- > 0;) {
      if (++pos[i] < a_shape[i]) break;
      pos[i] = 0;
    }
  }
  *ok = true;
  return index;
}

std::vector<std::int64_t> broadcast_shape(const std::vector<std::int64_t> &a,
                                          const std::vector<std::int64_t> &b, bool *ok) {
  const size_t rank = std::max(a.size(), b.size());
  std::vector<std::int64_t> out(rank, 1);
  *ok = true;
  for (size_t i = 0; i < rank; ++i) {
    const std::int64_t da = i < a.size() ? a[a.size() - 1 - i] : 1;
    const std::int64_t db = i < b.size() ? b[b.size() - 1 - i] : 1;
    if (da != db && da != 1 && db != 1) *ok = false;
    out[rank - 1 - i] = std::max(da, db);
  }
  return out;
}

std::vector<float> Reader::per_channel(const Tensor &t, int channels) const {
  // Right-aligned against N x C x H x W: every dimension but C must be 1.
  const size_t rank = t.shape.size();
  if (rank > 4) return {};
  for (size_t i = 0; i < rank; ++i) {
    const size_t axis = 4 - rank + i;
    if (axis != 1 && t.shape[i] != 1) return {};
    if (axis == 1 && t.shape[i] != 1 && t.shape[i] != channels) return {};
  }
  if (t.data.size() == 1) return t.data;
  if (t.data.size() == static_cast<size_t>(channels)) return t.data;
  return {};
}

void Reader::fake_quantize(const Layer &l) {
  if (input_count(l) != 5)
    fail(l, "FakeQuantize needs 5 inputs (x, input low/high, output low/high)");
  const std::vector<std::int64_t> levels_attr = ints(l, "levels", {}, true);
  if (levels_attr.size() != 1 || levels_attr[0] < 2 || levels_attr[0] > 65536)
    fail(l, "levels must be one integer from 2 to 65536");
  const int levels = static_cast<int>(levels_attr[0]);
  const Tensor *lim[4];
  const char *names[] = {"input_low", "input_high", "output_low", "output_high"};
  for (int i = 0; i < 4; ++i) lim[i] = &const_input(l, i + 1, names[i]);
  const Value &x = input(l, 0);
  if (x.is_const) {
    // Weights: evaluate the FakeQuantize (opset1 formula).
    const Tensor &t = x.constant;
    std::vector<size_t> idx[4];
    for (int i = 0; i < 4; ++i) {
      bool ok;
      idx[i] = broadcast_index(t.shape, lim[i]->shape, t.data.size(), &ok);
      if (!ok) fail(l, std::string("the ") + names[i] + " shape does not broadcast to the input's");
    }
    Value v;
    v.is_const = true;
    v.constant.shape = t.shape;
    v.constant.data.resize(t.data.size());
    v.constant.dequantized = t.integer || t.dequantized;
    for (size_t k = 0; k < t.data.size(); ++k) {
      const float il = lim[0]->data[idx[0][k]], ih = lim[1]->data[idx[1][k]];
      const float ol = lim[2]->data[idx[2][k]], oh = lim[3]->data[idx[3][k]];
      const float xv = t.data[k];
      float y;
      if (xv <= std::min(il, ih)) {
        y = ol;
      } else if (xv > std::max(il, ih)) {
        y = oh;
      } else {
        const float q = std::nearbyint((xv - il) / (ih - il) * (levels - 1));
        y = q / (levels - 1) * (oh - ol) + ol;
      }
      v.constant.data[k] = y;
    }
    ++info_.quantized_weights;
    set_output(l, std::move(v));
    return;
  }
  // Activations: a range kept in the graph.
  const int c = channels_of(x.node);
  std::vector<float> r[4];
  for (int i = 0; i < 4; ++i) {
    r[i] = per_channel(*lim[i], c);
    if (r[i].empty())
      fail(l, std::string("the ") + names[i] +
                  " of an activation must be a scalar or one value per channel");
  }
  auto widen = [&](std::vector<float> v) {
    if (v.size() == 1) v.assign(c, v[0]);
    return v;
  };
  std::vector<float> lo = widen(r[0]), hi = widen(r[1]), olo = widen(r[2]), ohi = widen(r[3]);
  for (int ch = 0; ch < c; ++ch) {
    if (lo[ch] != olo[ch] || hi[ch] != ohi[ch])
      fail(l,
           "input and output ranges differ on an activation; only ranges that quantise "
           "values in place (input range = output range) are supported");
    if (!(hi[ch] > lo[ch]))
      fail(l, "an empty range (high <= low) on channel " + std::to_string(ch));
  }
  Value v;
  v.node = x.node;
  v.range.valid = true;
  v.range.levels = levels;
  v.range.lo = *std::min_element(lo.begin(), lo.end());
  v.range.hi = *std::max_element(hi.begin(), hi.end());
  const bool uniform = std::all_of(lo.begin(), lo.end(), [&](float f) { return f == lo[0]; }) &&
                       std::all_of(hi.begin(), hi.end(), [&](float f) { return f == hi[0]; });
  if (!uniform) {
    v.range.channel_lo = lo;
    v.range.channel_hi = hi;
  }
  if (x.range.valid) fail(l, "a FakeQuantize of an already quantised value");
  ++info_.activation_ranges;
  set_output(l, std::move(v));
}

void Reader::window_attrs(const Layer &l, Node &n, int k_h, int k_w) {
  n.kernel_h = k_h;
  n.kernel_w = k_w;
  const auto strides = ints(l, "strides", {1, 1}, false);
  const auto dilations = ints(l, "dilations", {1, 1}, false);
  const auto pb = ints(l, "pads_begin", {0, 0}, false);
  const auto pe = ints(l, "pads_end", {0, 0}, false);
  if (strides.size() != 2 || dilations.size() != 2 || pb.size() != 2 || pe.size() != 2)
    fail(l, "strides, dilations and pads must have 2 values (2-D windows only)");
  for (auto v : {strides[0], strides[1], dilations[0], dilations[1]})
    if (v <= 0 || v > 1024) fail(l, "strides and dilations must be positive");
  for (auto v : {pb[0], pb[1], pe[0], pe[1]})
    if (v < 0 || v > 1024) fail(l, "pads must be from 0 to 1024");
  n.stride_h = static_cast<int>(strides[0]);
  n.stride_w = static_cast<int>(strides[1]);
  n.dilation_h = static_cast<int>(dilations[0]);
  n.dilation_w = static_cast<int>(dilations[1]);
  n.pad_top = static_cast<int>(pb[0]);
  n.pad_left = static_cast<int>(pb[1]);
  n.pad_bottom = static_cast<int>(pe[0]);
  n.pad_right = static_cast<int>(pe[1]);
  const std::string pad = str(l, "auto_pad", "explicit");
  if (pad == "explicit" || pad == "notset" || pad.empty())
    n.pad_mode = PadMode::kExplicit;
  else if (pad == "same_upper")
    n.pad_mode = PadMode::kSameUpper;
  else if (pad == "same_lower")
    n.pad_mode = PadMode::kSameLower;
  else if (pad == "valid")
    n.pad_mode = PadMode::kValid;
  else
    fail(l, "auto_pad=\"" + pad + "\" is not one of explicit, same_upper, same_lower, valid");
}

void Reader::convolution(const Layer &l, bool grouped) {
  if (input_count(l) != 2) fail(l, "needs 2 inputs (data, weights)");
  const Value &x = activation_input(l, 0);
  const Tensor &w = const_input(l, 1, "weights");
  const int in_c = channels_of(x.node);
  Node n;
  n.op = OpKind::kConvolution;
  n.name = l.name;
  std::int64_t groups = 1, out_c = 0, in_per_group = 0, kh = 0, kw = 0;
  if (grouped) {
    if (w.shape.size() != 5)
      fail(l, "GroupConvolution weights must be 5-D (groups, out/groups, in/groups, kh, kw)");
    groups = w.shape[0];
    out_c = w.shape[0] * w.shape[1];
    in_per_group = w.shape[2];
    kh = w.shape[3];
    kw = w.shape[4];
  } else {
    if (w.shape.size() != 4) fail(l, "Convolution weights must be 4-D (out, in, kh, kw)");
    out_c = w.shape[0];
    in_per_group = w.shape[1];
    kh = w.shape[2];
    kw = w.shape[3];
  }
  if (groups <= 0 || out_c <= 0 || kh <= 0 || kw <= 0 || kh > 1024 || kw > 1024)
    fail(l, "the weights have an empty or too large dimension");
  if (in_per_group * groups != in_c)
    fail(l, "the weights expect " + std::to_string(in_per_group * groups) +
                " input channels, the input has " + std::to_string(in_c));
  n.channels = static_cast<int>(out_c);
  n.groups = static_cast<int>(groups);
  window_attrs(l, n, static_cast<int>(kh), static_cast<int>(kw));
  n.weights = w.data;  // (G, O/G, I/G, kh, kw) is OIHW with I/G input channels
  n.weights_were_quantized = w.dequantized || w.integer;
  n.inputs = {x.node};
  n.input_range = x.range;
  if (!x.range.valid) raw(l, x);
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::arithmetic(const Layer &l) {
  if (input_count(l) != 2) fail(l, "needs 2 inputs");
  const std::string broadcast = str(l, "auto_broadcast", "numpy");
  if (broadcast != "numpy" && broadcast != "none")
    fail(l, "auto_broadcast=\"" + broadcast + "\" is not supported");
  const Value &a = input(l, 0), &b = input(l, 1);
  const bool mul = l.type == "Multiply", sub = l.type == "Subtract";
  if (a.is_const && b.is_const) {
    bool ok;
    Value v;
    v.is_const = true;
    v.constant.shape = broadcast_shape(a.constant.shape, b.constant.shape, &ok);
    if (!ok) fail(l, "the two constants' shapes do not broadcast");
    size_t count = 1;
    for (auto d : v.constant.shape) count *= static_cast<size_t>(d);
    bool ok_a, ok_b;
    auto ia = broadcast_index(v.constant.shape, a.constant.shape, count, &ok_a);
    auto ib = broadcast_index(v.constant.shape, b.constant.shape, count, &ok_b);
    if (!ok_a || !ok_b) fail(l, "the two constants' shapes do not broadcast");
    v.constant.data.resize(count);
    for (size_t k = 0; k < count; ++k) {
      const float x = a.constant.data[ia[k]], y = b.constant.data[ib[k]];
      v.constant.data[k] = mul ? x * y : sub ? x - y : x + y;
    }
    v.constant.dequantized = a.constant.dequantized || b.constant.dequantized;
    set_output(l, std::move(v));
    return;
  }
  if (!a.is_const && !b.is_const) {
    if (mul || sub) fail(l, l.type + " of two computed values is not supported (only Add)");
    if (channels_of(a.node) != channels_of(b.node))
      fail(l, "adds values of " + std::to_string(channels_of(a.node)) + " and " +
                  std::to_string(channels_of(b.node)) + " channels");
    Node n;
    n.op = OpKind::kAdd;
    n.name = l.name;
    n.inputs = {materialize(l, a), materialize(l, b)};
    n.channels = channels_of(a.node);
    Value v;
    v.node = graph_.add(std::move(n));
    set_output(l, std::move(v));
    return;
  }
  // A computed value and a constant: y = x * s, x + c, x - c or c - x.
  const Value &x = a.is_const ? b : a;
  const Tensor &k = a.is_const ? a.constant : b.constant;
  const int c = channels_of(x.node);
  std::vector<float> vals = per_channel(k, c);
  if (vals.empty())
    fail(l, "the constant must be a scalar or one value per channel of the " + std::to_string(c) +
                "-channel input");
  if (vals.size() == 1) vals.assign(c, vals[0]);
  std::vector<float> scale(c, 1.0f), shift(c, 0.0f);
  for (int i = 0; i < c; ++i) {
    if (mul)
      scale[i] = vals[i];
    else if (sub && a.is_const)  // c - x
      scale[i] = -1.0f, shift[i] = vals[i];
    else
      shift[i] = sub ? -vals[i] : vals[i];
  }
  if (can_fold_into(l, x)) {
    Node &n = graph_.nodes[x.node];
    if (n.op == OpKind::kConvolution) {
      const size_t per_out = n.weights.size() / n.channels;
      if (n.bias.empty()) n.bias.assign(n.channels, 0.0f);
      for (int o = 0; o < n.channels; ++o) {
        if (scale[o] != 1.0f)
          for (size_t j = 0; j < per_out; ++j) n.weights[o * per_out + j] *= scale[o];
        n.bias[o] = n.bias[o] * scale[o] + shift[o];
      }
      set_output(l, x);
      return;
    }
    if (n.op == OpKind::kChannelAffine) {
      std::vector<float> s0 = n.scale, t0 = n.shift;
      if (s0.size() <= 1) s0.assign(c, s0.empty() ? 1.0f : s0[0]);
      if (t0.size() <= 1) t0.assign(c, t0.empty() ? 0.0f : t0[0]);
      for (int i = 0; i < c; ++i) {
        s0[i] *= scale[i];
        t0[i] = t0[i] * scale[i] + shift[i];
      }
      n.scale = s0;
      n.shift = t0;
      n.name = l.name;
      set_output(l, x);
      return;
    }
  }
  Node n;
  n.op = OpKind::kChannelAffine;
  n.name = l.name;
  n.inputs = {materialize(l, x)};
  n.channels = c;
  n.scale = scale;
  n.shift = shift;
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::activation(const Layer &l) {
  if (input_count(l) != 1) fail(l, "needs 1 input");
  const Value &x = activation_input(l, 0);
  Activation act;
  if (l.type == "ReLU") {
    act = Activation::relu();
  } else if (l.type == "Elu") {
    act = Activation::elu(real(l, "alpha", 1.0f, true));
  } else if (l.type == "Clip") {
    const float lo = real(l, "min", 0, true), hi = real(l, "max", 0, true);
    if (!(hi >= lo)) fail(l, "max is below min");
    act = Activation::clip(lo, hi);
  } else if (l.type == "Sigmoid") {
    act.kind = ActivationKind::kSigmoid;
  } else {
    act.kind = ActivationKind::kTanh;
  }
  if (can_fold_into(l, x)) {
    const OpKind op = graph_.nodes[x.node].op;
    if (op == OpKind::kConvolution || op == OpKind::kChannelAffine || op == OpKind::kAdd) {
      graph_.nodes[x.node].activation = act;
      set_output(l, x);
      return;
    }
  }
  Node n;
  n.op = OpKind::kActivation;
  n.name = l.name;
  n.inputs = {materialize(l, x)};
  n.channels = channels_of(x.node);
  n.activation = act;
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::concat(const Layer &l) {
  const std::vector<std::int64_t> axis = ints(l, "axis", {1}, false);
  if (axis.size() != 1 || (axis[0] != 1 && axis[0] != -3))
    fail(l, "only concatenation along channels (axis 1) is supported");
  const size_t count = input_count(l);
  if (count == 0) fail(l, "has no inputs");
  Node n;
  n.op = OpKind::kConcat;
  n.name = l.name;
  for (size_t i = 0; i < l.inputs.size(); ++i) {
    n.inputs.push_back(materialize(l, activation_input(l, i)));
    n.channels += channels_of(n.inputs.back());
  }
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::interpolate(const Layer &l) {
  const Value &x = activation_input(l, 0);
  if (l.inputs.empty() || l.outputs.empty() || l.inputs[0].dims.size() != 4 ||
      l.outputs[0].dims.size() != 4)
    fail(l, "the input and output ports must state 4-D dims (the zoom is read from them)");
  const auto &in = l.inputs[0].dims, &out = l.outputs[0].dims;
  if (in[0] != out[0] || in[1] != out[1]) fail(l, "only spatial (H, W) resizing is supported");
  if (in[2] <= 0 || in[3] <= 0 || out[2] % in[2] || out[3] % in[3])
    fail(l, "only integer zoom factors are supported (" + std::to_string(in[3]) + "x" +
                std::to_string(in[2]) + " -> " + std::to_string(out[3]) + "x" +
                std::to_string(out[2]) + ")");
  Node n;
  n.op = OpKind::kResize;
  n.name = l.name;
  n.zoom_h = static_cast<int>(out[2] / in[2]);
  n.zoom_w = static_cast<int>(out[3] / in[3]);
  const std::string mode = str(l, "mode", "");
  if (mode == "nearest")
    n.bilinear = false;
  else if (mode == "linear" || mode == "linear_onnx" || mode == "bilinear")
    n.bilinear = true;
  else
    fail(l, "mode=\"" + mode + "\" is not supported (nearest, linear, linear_onnx)");
  if (str(l, "antialias", "false") == "true" || str(l, "antialias", "0") == "1")
    fail(l, "antialias is not supported");
  for (const char *k : {"pads_begin", "pads_end"})
    for (auto p : ints(l, k, {}, false))
      if (p != 0) fail(l, std::string(k) + " must be zeros");
  if (l.version == "opset1") {
    const std::string ac = str(l, "align_corners", "false");
    n.coordinates = (ac == "true" || ac == "1") ? ResizeCoordinates::kAlignCorners
                                                : ResizeCoordinates::kHalfPixel;
  } else {
    const std::string ct = str(l, "coordinate_transformation_mode", "half_pixel");
    if (ct == "half_pixel" || ct == "pytorch_half_pixel")
      n.coordinates = ResizeCoordinates::kHalfPixel;
    else if (ct == "asymmetric")
      n.coordinates = ResizeCoordinates::kAsymmetric;
    else if (ct == "align_corners")
      n.coordinates = ResizeCoordinates::kAlignCorners;
    else
      fail(l, "coordinate_transformation_mode=\"" + ct + "\" is not supported");
    if (!n.bilinear) {
      const std::string nm = str(l, "nearest_mode", "round_prefer_floor");
      if (ct != "asymmetric" || nm != "floor")
        fail(l,
             "nearest resizing is supported with coordinate_transformation_mode=asymmetric "
             "and nearest_mode=floor only");
    }
  }
  n.inputs = {materialize(l, x)};
  n.channels = channels_of(x.node);
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::pooling(const Layer &l, bool max) {
  const Value &x = activation_input(l, 0);
  const auto kernel = ints(l, "kernel", {}, true);
  if (kernel.size() != 2 || kernel[0] <= 0 || kernel[1] <= 0 || kernel[0] > 1024 ||
      kernel[1] > 1024)
    fail(l, "the kernel must have 2 positive sizes");
  Node n;
  n.op = max ? OpKind::kMaxPool : OpKind::kAvgPool;
  n.name = l.name;
  window_attrs(l, n, static_cast<int>(kernel[0]), static_cast<int>(kernel[1]));
  if (str(l, "rounding_type", "floor") != "floor")
    fail(l, "rounding_type=\"" + str(l, "rounding_type", "") + "\" is not supported (floor)");
  if (!max) {
    const std::string ex = str(l, "exclude-pad", "false");
    if (ex != "true" && !(n.pad_top == 0 && n.pad_left == 0 && n.pad_bottom == 0 &&
                          n.pad_right == 0 && n.pad_mode == PadMode::kExplicit))
      fail(l, "average pooling that counts padded cells (exclude-pad=false) is not supported");
  }
  n.inputs = {materialize(l, x)};
  n.channels = channels_of(x.node);
  Value v;
  v.node = graph_.add(std::move(n));
  set_output(l, std::move(v));
}

void Reader::import_layer(const Layer &l) {
  const std::string &t = l.type;
  if (t == "Parameter") return parameter(l);
  if (t == "Const") return constant(l);
  if (graph_.nodes.empty() && t != "Result") {
    // Only constant subgraphs may come before the input.
    bool all_const = true;
    for (size_t i = 0; i < l.inputs.size(); ++i) all_const = all_const && input(l, i).is_const;
    if (!all_const || l.inputs.empty()) fail(l, "comes before the Parameter");
  }
  if (t == "Convert") return convert(l);
  if (t == "Reshape") return reshape(l);
  if (t == "FakeQuantize") return fake_quantize(l);
  if (t == "Convolution") return convolution(l, false);
  if (t == "GroupConvolution") return convolution(l, true);
  if (t == "Multiply" || t == "Add" || t == "Subtract") return arithmetic(l);
  if (t == "ReLU" || t == "Elu" || t == "Clip" || t == "Sigmoid" || t == "Tanh")
    return activation(l);
  if (t == "Concat") return concat(l);
  if (t == "Interpolate") return interpolate(l);
  if (t == "MaxPool") return pooling(l, true);
  if (t == "AvgPool") return pooling(l, false);
  if (t == "Result") {
    const Value &x = activation_input(l, 0);
    const std::string name = [&] {
      auto src = source_of_.at({l.id, l.inputs[0].id});
      return layers_[layer_index_.at(src.first)].name;
    }();
    results_.emplace_back(name, materialize(l, x));
    return;
  }
  fail(l, "the operation '" + t +
              "' is not supported by gst-pose's OpenVINO IR reader (supported: Parameter, Const, "
              "Convert, Reshape of constants, Multiply, Add, Subtract, Convolution, "
              "GroupConvolution, ReLU, Elu, Clip, Sigmoid, Tanh, Concat, Interpolate, MaxPool, "
              "AvgPool, FakeQuantize, Result)");
}

void Reader::run(Graph *graph, OpenVinoIrInfo *info) {
  parse_xml();
  info_.version = version_;
  info_.name = net_name_;
  for (const Layer &l : layers_) {
    auto it = std::find_if(info_.layer_counts.begin(), info_.layer_counts.end(),
                           [&](const auto &c) { return c.first == l.type; });
    if (it == info_.layer_counts.end())
      info_.layer_counts.emplace_back(l.type, 1);
    else
      ++it->second;
  }
  for (int i : topological_order()) import_layer(layers_[i]);
  if (graph_.nodes.empty()) fail("the network has no Parameter (input)");
  if (results_.empty()) fail("the network has no Result (output)");
  // Several outputs: one tensor, fewer channels first (OpenPose-style
  // models: the part heatmaps before the twice as many PAF channels).
  std::stable_sort(results_.begin(), results_.end(), [&](const auto &a, const auto &b) {
    return channels_of(a.second) < channels_of(b.second);
  });
  for (const auto &r : results_) graph_.output_names.push_back(r.first);
  if (results_.size() == 1) {
    graph_.output = results_[0].second;
  } else {
    Node n;
    n.op = OpKind::kConcat;
    n.name = "output";
    for (const auto &r : results_) {
      n.inputs.push_back(r.second);
      n.channels += channels_of(r.second);
    }
    graph_.output = graph_.add(std::move(n));
  }
  graph_.source = "OpenVINO IR v" + std::to_string(version_) + " '" + xml_label_ + "'";
  std::string err;
  if (!validate_graph(graph_, &err)) fail(err);
  *graph = std::move(graph_);
  if (info) *info = std::move(info_);
}

bool read_file(const std::string &path, std::uint64_t limit, std::string *out, std::string *error,
               const char *what) {
  std::string why;
  if (read_regular_file(path, out, &why, limit)) return true;
  *error = "cannot open the OpenVINO IR " + std::string(what) + " '" + path + "': " + why;
  return false;
}

}  // namespace

std::string openvino_bin_path(const std::string &xml_path) {
  const size_t slash = xml_path.find_last_of('/');
  const size_t dot = xml_path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
    return xml_path.substr(0, dot) + ".bin";
  return xml_path + ".bin";
}

bool read_openvino_ir_from_memory(const std::string &xml, const std::vector<std::uint8_t> &bin,
                                  const std::string &xml_label, const std::string &bin_label,
                                  Graph *graph, std::string *error, OpenVinoIrInfo *info) {
  try {
    Reader reader(xml, bin, xml_label, bin_label);
    reader.run(graph, info);
    if (error) error->clear();
    return true;
  } catch (const IrError &e) {
    if (error) *error = e.what();
  } catch (const std::exception &e) {
    if (error) *error = "'" + xml_label + "': reading the OpenVINO IR failed: " + e.what();
  }
  return false;
}

bool read_openvino_ir(const std::string &xml_path, const std::string &bin_path, Graph *graph,
                      std::string *error, OpenVinoIrInfo *info) {
  std::string err, xml, bin_text;
  const std::string bin = bin_path.empty() ? openvino_bin_path(xml_path) : bin_path;
  if (!read_file(xml_path, kMaxXmlBytes, &xml, &err, "graph")) {
    if (error) *error = err;
    return false;
  }
  if (!read_file(bin, kMaxBinBytes, &bin_text, &err, "weights file (.bin)")) {
    if (error) *error = err + " (the weights of '" + xml_path + "')";
    return false;
  }
  std::vector<std::uint8_t> bytes(bin_text.begin(), bin_text.end());
  bin_text.clear();
  bin_text.shrink_to_fit();
  return read_openvino_ir_from_memory(xml, bytes, xml_path, bin, graph, error, info);
}

}  // namespace pose::net
