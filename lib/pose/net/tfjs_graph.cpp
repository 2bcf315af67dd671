// TensorFlow.js graph model -> pose::net::Graph (tfjs_graph.h).
#include "pose/net/tfjs_graph.h"

#include <json-glib/json-glib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pose/io/json_scan.h"
#include "pose/io/regular_file.h"
#include "pose/net/tf_nodes.h"

namespace pose::net {
namespace {

using tf::AttrValue;
using tf::NodeDef;
using tf::Tensor;
using tf::TensorShape;

struct TfjsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string &msg) { throw TfjsError(msg); }

// Bounds far above the landmark models' (95 KB of JSON, 5.4 MB of weights).
constexpr std::size_t kMaxJsonBytes = std::size_t{16} << 20;
constexpr std::size_t kMaxWeightBytes = std::size_t{64} << 20;
constexpr std::size_t kMaxShards = 1024;

// --- JSON access, every step checked ---------------------------------------

JsonObject *object_member(JsonObject *o, const char *key, const std::string &where,
                          bool required = true) {
  JsonNode *n = o ? json_object_get_member(o, key) : nullptr;
  if (!n) {
    if (required) fail(where + ": no \"" + key + "\"");
    return nullptr;
  }
  if (!JSON_NODE_HOLDS_OBJECT(n)) fail(where + ": \"" + key + "\" must be an object");
  return json_node_get_object(n);
}

JsonArray *array_member(JsonObject *o, const char *key, const std::string &where,
                        bool required = true) {
  JsonNode *n = o ? json_object_get_member(o, key) : nullptr;
  if (!n) {
    if (required) fail(where + ": no \"" + key + "\"");
    return nullptr;
  }
  if (!JSON_NODE_HOLDS_ARRAY(n)) fail(where + ": \"" + key + "\" must be an array");
  return json_node_get_array(n);
}

std::string string_of(JsonNode *n, const std::string &where) {
  if (!n || !JSON_NODE_HOLDS_VALUE(n) || json_node_get_value_type(n) != G_TYPE_STRING)
    fail(where + " must be a string");
  const char *s = json_node_get_string(n);
  return s ? s : "";
}

std::string string_member(JsonObject *o, const char *key, const std::string &where,
                          bool required = true) {
  JsonNode *n = o ? json_object_get_member(o, key) : nullptr;
  if (!n) {
    if (required) fail(where + ": no \"" + key + "\"");
    return {};
  }
  return string_of(n, where + ": \"" + key + "\"");
}

// A 64-bit integer: proto3's JSON writes them as strings ("224"), some writers
// as numbers.
std::int64_t int_of(JsonNode *n, const std::string &where) {
  if (n && JSON_NODE_HOLDS_VALUE(n)) {
    const GType t = json_node_get_value_type(n);
    if (t == G_TYPE_INT64) return json_node_get_int(n);
    if (t == G_TYPE_DOUBLE) {
      const double d = json_node_get_double(n);
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.0e15)
        return static_cast<std::int64_t>(d);
    }
    if (t == G_TYPE_STRING) {
      const char *s = json_node_get_string(n);
      if (s && *s) {
        errno = 0;
        char *end = nullptr;
        const long long v = std::strtoll(s, &end, 10);
        if (errno == 0 && end && *end == '\0') return v;
      }
    }
  }
  fail(where + " must be an integer");
}

double double_of(JsonNode *n, const std::string &where) {
  if (n && JSON_NODE_HOLDS_VALUE(n)) {
    const GType t = json_node_get_value_type(n);
    if (t == G_TYPE_INT64) return static_cast<double>(json_node_get_int(n));
    if (t == G_TYPE_DOUBLE) return json_node_get_double(n);
    if (t == G_TYPE_STRING) {  // proto3 JSON: "NaN", "Infinity", "-Infinity"
      const std::string s = json_node_get_string(n) ? json_node_get_string(n) : "";
      if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
      if (s == "Infinity") return std::numeric_limits<double>::infinity();
      if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
    }
  }
  fail(where + " must be a number");
}

bool bool_of(JsonNode *n, const std::string &where) {
  if (!n || !JSON_NODE_HOLDS_VALUE(n) || json_node_get_value_type(n) != G_TYPE_BOOLEAN)
    fail(where + " must be true or false");
  return json_node_get_boolean(n);
}

std::string base64_decoded(const std::string &text) {
  gsize len = 0;
  guchar *bytes = g_base64_decode(text.c_str(), &len);
  std::string out(reinterpret_cast<const char *>(bytes), len);
  g_free(bytes);
  return out;
}

// types.proto's names of the data types the mapping knows.
int data_type(JsonNode *n, const std::string &where) {
  if (n && JSON_NODE_HOLDS_VALUE(n) && json_node_get_value_type(n) == G_TYPE_INT64)
    return static_cast<int>(std::clamp<std::int64_t>(json_node_get_int(n), 0, 1000));
  const std::string s = string_of(n, where);
  if (s == "DT_FLOAT") return tf::kDtFloat;
  if (s == "DT_INT32") return tf::kDtInt32;
  if (s == "DT_INT64") return tf::kDtInt64;
  if (s == "DT_BOOL") return tf::kDtBool;
  if (s == "DT_HALF") return tf::kDtHalf;
  return -1;  // another type: the operator that reads it says what it needs
}

TensorShape shape_of(JsonObject *o, const std::string &where) {
  TensorShape shape;
  if (JsonNode *u = json_object_get_member(o, "unknownRank"))
    shape.unknown_rank = bool_of(u, where + ": unknownRank");
  JsonArray *dims = array_member(o, "dim", where, false);
  if (!dims) return shape;
  const guint n = json_array_get_length(dims);
  if (n > tf::kMaxRank) fail(where + ": more than 8 dimensions");
  for (guint k = 0; k < n; ++k) {
    JsonNode *d = json_array_get_element(dims, k);
    if (!JSON_NODE_HOLDS_OBJECT(d)) fail(where + ": a dim must be an object");
    JsonNode *size = json_object_get_member(json_node_get_object(d), "size");
    shape.dims.push_back(size ? int_of(size, where + ": dim size") : 0);
  }
  return shape;
}

// An inline constant (values in the JSON rather than the weights): the
// converter writes none for these models, but the format allows them.
Tensor tensor_of(JsonObject *o, const std::string &where) {
  Tensor t;
  if (JsonNode *dt = json_object_get_member(o, "dtype")) t.dtype = data_type(dt, where + ": dtype");
  if (JsonObject *s = object_member(o, "tensorShape", where, false))
    t.shape = shape_of(s, where + ": tensorShape");
  const std::size_t limit = static_cast<std::size_t>(tf::kMaxElements);
  if (JsonArray *fv = array_member(o, "floatVal", where, false)) {
    if (json_array_get_length(fv) > limit) fail(where + ": too many values");
    for (guint k = 0; k < json_array_get_length(fv); ++k)
      t.float_val.push_back(
          static_cast<float>(double_of(json_array_get_element(fv, k), where + ": floatVal")));
  }
  for (const char *key : {"intVal", "int64Val", "halfVal"}) {
    if (JsonArray *iv = array_member(o, key, where, false)) {
      if (json_array_get_length(iv) > limit) fail(where + ": too many values");
      for (guint k = 0; k < json_array_get_length(iv); ++k)
        t.int_val.push_back(int_of(json_array_get_element(iv, k), where + ": " + key));
    }
  }
  if (JsonNode *c = json_object_get_member(o, "tensorContent")) {
    // Decoded into the value lists (a Tensor's content is a view into bytes
    // that outlive it; here none do).
    const std::string bytes = base64_decoded(string_of(c, where + ": tensorContent"));
    const std::size_t es = t.dtype == tf::kDtHalf ? 2 : t.dtype == tf::kDtInt64 ? 8 : 4;
    if (bytes.size() % es) fail(where + ": tensorContent is not a whole number of values");
    for (std::size_t k = 0; k < bytes.size(); k += es) {
      if (t.dtype == tf::kDtFloat) {
        float v;
        std::memcpy(&v, bytes.data() + k, 4);
        t.float_val.push_back(v);
      } else if (t.dtype == tf::kDtHalf) {
        std::uint16_t v;
        std::memcpy(&v, bytes.data() + k, 2);
        t.int_val.push_back(v);
      } else if (t.dtype == tf::kDtInt32) {
        std::int32_t v;
        std::memcpy(&v, bytes.data() + k, 4);
        t.int_val.push_back(v);
      } else if (t.dtype == tf::kDtInt64) {
        std::int64_t v;
        std::memcpy(&v, bytes.data() + k, 8);
        t.int_val.push_back(v);
      } else {
        fail(where + ": tensorContent of an unsupported data type");
      }
    }
  }
  return t;
}

AttrValue attr_of(JsonNode *node, const std::string &where) {
  if (!JSON_NODE_HOLDS_OBJECT(node)) fail(where + " must be an object");
  JsonObject *o = json_node_get_object(node);
  AttrValue a;
  if (JsonNode *n = json_object_get_member(o, "s"))
    a.s = base64_decoded(string_of(n, where + ": s"));
  if (JsonNode *n = json_object_get_member(o, "i")) a.i = int_of(n, where + ": i");
  if (JsonNode *n = json_object_get_member(o, "f"))
    a.f = static_cast<float>(double_of(n, where + ": f"));
  if (JsonNode *n = json_object_get_member(o, "b")) a.b = bool_of(n, where + ": b");
  if (JsonNode *n = json_object_get_member(o, "type")) a.type = data_type(n, where + ": type");
  if (JsonObject *s = object_member(o, "shape", where, false)) {
    a.has_shape = true;
    a.shape = shape_of(s, where + ": shape");
  }
  if (JsonObject *t = object_member(o, "tensor", where, false)) {
    a.has_tensor = true;
    a.tensor = tensor_of(t, where + ": tensor");
  }
  if (JsonObject *l = object_member(o, "list", where, false)) {
    a.has_list = true;
    if (JsonArray *ints = array_member(l, "i", where + ": list", false)) {
      if (json_array_get_length(ints) > tf::kMaxInputs) fail(where + ": list too long");
      for (guint k = 0; k < json_array_get_length(ints); ++k)
        a.list_i.push_back(int_of(json_array_get_element(ints, k), where + ": list.i"));
    }
    if (JsonArray *strs = array_member(l, "s", where + ": list", false)) {
      if (json_array_get_length(strs) > tf::kMaxInputs) fail(where + ": list too long");
      for (guint k = 0; k < json_array_get_length(strs); ++k)
        a.list_s.push_back(
            base64_decoded(string_of(json_array_get_element(strs, k), where + ": list.s")));
    }
  }
  return a;
}

std::vector<NodeDef> nodes_of(JsonObject *topology) {
  JsonArray *nodes = array_member(topology, "node", "modelTopology");
  const guint count = json_array_get_length(nodes);
  if (count == 0) fail("modelTopology has no nodes");
  if (count > tf::kMaxNodes) fail("modelTopology has more than 2^20 nodes");
  std::vector<NodeDef> defs;
  defs.reserve(count);
  for (guint k = 0; k < count; ++k) {
    JsonNode *jn = json_array_get_element(nodes, k);
    const std::string where = "modelTopology node " + std::to_string(k);
    if (!JSON_NODE_HOLDS_OBJECT(jn)) fail(where + " must be an object");
    JsonObject *o = json_node_get_object(jn);
    NodeDef d;
    d.name = string_member(o, "name", where);
    const std::string named = where + " '" + tf::printable(d.name) + "'";
    d.op = string_member(o, "op", named);
    if (JsonArray *in = array_member(o, "input", named, false)) {
      if (json_array_get_length(in) > tf::kMaxInputs) fail(named + ": too many inputs");
      for (guint j = 0; j < json_array_get_length(in); ++j)
        d.inputs.push_back(string_of(json_array_get_element(in, j), named + ": an input"));
    }
    if (JsonObject *attrs = object_member(o, "attr", named, false)) {
      std::vector<std::string> keys;
      GList *members = json_object_get_members(attrs);
      for (GList *m = members; m; m = m->next)
        keys.emplace_back(static_cast<const char *>(m->data));
      g_list_free(members);
      for (const std::string &key : keys)
        d.attrs[key] = attr_of(json_object_get_member(attrs, key.c_str()),
                               named + ": attr " + tf::printable(key));
    }
    defs.push_back(std::move(d));
  }
  return defs;
}

// --- Weights ----------------------------------------------------------------

std::int64_t element_count(const std::vector<std::int64_t> &shape, const std::string &where) {
  std::int64_t count = 1;
  for (std::int64_t d : shape) {
    if (d < 0) fail(where + ": negative dimension");
    if (d > tf::kMaxElements) fail(where + ": over 2^24 elements");
    count *= d;
    if (count > tf::kMaxElements) fail(where + ": over 2^24 elements");
  }
  return count;
}

// The weights of every group, by name, as constants.
std::map<std::string, Tensor> read_weights(JsonArray *manifest, const TfjsShardReader &read_shard) {
  std::map<std::string, Tensor> weights;
  std::size_t total_bytes = 0, shards = 0;
  for (guint g = 0; g < json_array_get_length(manifest); ++g) {
    const std::string gwhere = "weightsManifest group " + std::to_string(g);
    JsonNode *gn = json_array_get_element(manifest, g);
    if (!JSON_NODE_HOLDS_OBJECT(gn)) fail(gwhere + " must be an object");
    JsonObject *group = json_node_get_object(gn);
    JsonArray *paths = array_member(group, "paths", gwhere);
    JsonArray *list = array_member(group, "weights", gwhere);
    // The group's shards, concatenated.
    std::string bytes;
    for (guint p = 0; p < json_array_get_length(paths); ++p) {
      const std::string path = string_of(json_array_get_element(paths, p), gwhere + ": a path");
      if (path.empty() || path.find('/') != std::string::npos ||
          path.find('\\') != std::string::npos || path == "." || path == "..")
        fail(gwhere + ": shard path '" + tf::printable(path) +
             "' is not a plain file name next to the model");
      if (++shards > kMaxShards) fail("more than 1024 weight shards");
      std::string shard, err;
      if (!read_shard(path, kMaxWeightBytes - total_bytes, &shard, &err))
        fail("weight shard '" + tf::printable(path) + "': " + err);
      total_bytes += shard.size();
      if (total_bytes > kMaxWeightBytes) fail("the weight shards hold over 64 MiB");
      bytes += shard;
    }
    std::size_t offset = 0;
    for (guint k = 0; k < json_array_get_length(list); ++k) {
      const std::string kwhere = gwhere + " weight " + std::to_string(k);
      JsonNode *wn = json_array_get_element(list, k);
      if (!JSON_NODE_HOLDS_OBJECT(wn)) fail(kwhere + " must be an object");
      JsonObject *w = json_node_get_object(wn);
      const std::string name = string_member(w, "name", kwhere);
      const std::string where = "weight '" + tf::printable(name) + "'";
      const std::string dtype = string_member(w, "dtype", where);
      std::vector<std::int64_t> shape;
      JsonArray *sa = array_member(w, "shape", where);
      if (json_array_get_length(sa) > tf::kMaxRank) fail(where + ": more than 8 dimensions");
      for (guint d = 0; d < json_array_get_length(sa); ++d)
        shape.push_back(int_of(json_array_get_element(sa, d), where + ": shape"));
      const auto count = static_cast<std::size_t>(element_count(shape, where));
      // How its values are stored.
      std::string stored = dtype;
      double scale = 1.0, min = 0.0;
      if (JsonObject *q = object_member(w, "quantization", where, false)) {
        stored = string_member(q, "dtype", where + ": quantization");
        if (stored == "uint8" || stored == "uint16") {
          JsonNode *s = json_object_get_member(q, "scale"), *m = json_object_get_member(q, "min");
          if (!s || !m) fail(where + ": " + stored + " quantization without scale and min");
          scale = double_of(s, where + ": quantization scale");
          min = double_of(m, where + ": quantization min");
          if (!std::isfinite(scale) || !std::isfinite(min))
            fail(where + ": quantization scale or min is not finite");
        } else if (stored != "float16") {
          fail(where + ": quantization dtype '" + tf::printable(stored) +
               "' is not supported (float16, uint8, uint16)");
        }
        if (dtype != "float32" && !(dtype == "int32" && stored != "float16"))
          fail(where + ": a quantized " + tf::printable(dtype) + " weight is not supported");
      }
      std::size_t es = 0;
      if (stored == "float32" || stored == "int32")
        es = 4;
      else if (stored == "float16" || stored == "uint16")
        es = 2;
      else if (stored == "uint8" || stored == "bool")
        es = 1;
      else
        fail(where + ": dtype '" + tf::printable(stored) + "' is not supported");
      const std::size_t need = count * es;  // <= 2^24 * 4: no overflow
      if (need > bytes.size() - offset)
        fail(where + " runs past the end of its shards (" + std::to_string(bytes.size()) +
             " bytes; the manifest's weights need more: a truncated or mismatched .bin)");
      const char *p = bytes.data() + offset;
      offset += need;
      Tensor t;
      t.shape.dims = shape;
      const bool integer = dtype == "int32" || dtype == "bool";
      t.dtype = integer ? tf::kDtInt32 : tf::kDtFloat;
      if (integer)
        t.int_val.resize(count);
      else
        t.float_val.resize(count);
      for (std::size_t e = 0; e < count; ++e) {
        double v = 0.0;
        if (stored == "float32") {
          float f;
          std::memcpy(&f, p + 4 * e, 4);
          v = f;
        } else if (stored == "int32") {
          std::int32_t i;
          std::memcpy(&i, p + 4 * e, 4);
          v = i;
        } else if (stored == "float16") {
          std::uint16_t h;
          std::memcpy(&h, p + 2 * e, 2);
          v = tf::half_to_float(h);
        } else if (stored == "uint16") {
          std::uint16_t q;
          std::memcpy(&q, p + 2 * e, 2);
          v = min + q * scale;
        } else if (stored == "uint8") {
          v = min + static_cast<std::uint8_t>(p[e]) * scale;
        } else {  // bool
          v = p[e] != 0;
        }
        if (integer) {
          if (!(std::fabs(v) < 2147483648.0)) fail(where + ": integer value out of range");
          t.int_val[e] = static_cast<std::int64_t>(std::nearbyint(v));
        } else {
          t.float_val[e] = static_cast<float>(v);
        }
      }
      if (!weights.emplace(name, std::move(t)).second)
        fail("two weights are named '" + tf::printable(name) + "'");
    }
    if (offset != bytes.size())
      fail(gwhere + ": its shards hold " + std::to_string(bytes.size()) +
           " bytes, its weights take " + std::to_string(offset) +
           " (a mismatched .bin for this .json)");
  }
  return weights;
}

// Natural order of names: digit runs compare as numbers (Identity_2 before
// Identity_10).
bool natural_less(const std::string &a, const std::string &b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && a[i2] == '0') ++i2;
      while (j2 < b.size() && b[j2] == '0') ++j2;
      std::size_t ie = i2, je = j2;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      if (ie - i2 != je - j2) return ie - i2 < je - j2;
      const int c = a.compare(i2, ie - i2, b, j2, je - j2);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

struct ParserDeleter {
  void operator()(JsonParser *p) const { g_object_unref(p); }
};

void import(std::string_view json, const TfjsShardReader &read_shard, Graph *graph) {
  if (json.size() > kMaxJsonBytes) fail("the model JSON is over 16 MiB");
  const JsonScanResult scan = scan_json_structure(json);
  if (!scan.ok) fail("invalid JSON: " + scan.error);
  std::unique_ptr<JsonParser, ParserDeleter> parser(json_parser_new());
  GError *err = nullptr;
  if (!json_parser_load_from_data(parser.get(), json.data(), static_cast<gssize>(json.size()),
                                  &err)) {
    const std::string msg = err ? err->message : "parse error";
    g_clear_error(&err);
    fail("invalid JSON: " + msg);
  }
  JsonNode *root = json_parser_get_root(parser.get());
  if (!root || !JSON_NODE_HOLDS_OBJECT(root)) fail("the model JSON is not an object");
  JsonObject *top = json_node_get_object(root);
  if (json_object_has_member(top, "format")) {
    const std::string format = string_member(top, "format", "the model");
    if (format != "graph-model")
      fail("format '" + tf::printable(format) +
           "' is not a TensorFlow.js graph model (a layers-model needs converting with "
           "tensorflowjs_converter --output_format=tfjs_graph_model)");
  }
  JsonObject *topology = object_member(top, "modelTopology", "the model");
  std::vector<NodeDef> defs = nodes_of(topology);
  JsonArray *manifest = array_member(top, "weightsManifest", "the model");
  std::map<std::string, Tensor> weights = read_weights(manifest, read_shard);

  // Constants take their values from the manifest (the node holds the dtype
  // and shape only), or keep what the JSON gives inline.
  for (NodeDef &d : defs) {
    if (d.op != "Const") continue;
    auto it = weights.find(d.name);
    AttrValue &value = d.attrs["value"];
    if (it == weights.end()) {
      const bool inline_values =
          value.has_tensor && (!value.tensor.float_val.empty() || !value.tensor.int_val.empty() ||
                               element_count(value.tensor.shape.dims, "constant") == 0);
      if (!inline_values)
        fail("constant '" + tf::printable(d.name) + "' has no value in the weights manifest");
      continue;
    }
    if (value.has_tensor && !value.tensor.shape.unknown_rank && !value.tensor.shape.dims.empty() &&
        value.tensor.shape.dims != it->second.shape.dims)
      fail("constant '" + tf::printable(d.name) +
           "': the weights manifest gives it another shape than the graph");
    value.has_tensor = true;
    value.tensor = std::move(it->second);
    weights.erase(it);
  }

  // The outputs: the signature's, in natural order of their tensor names.
  tf::MappingOptions mapping;
  if (JsonObject *signature = object_member(top, "signature", "the model", false)) {
    if (JsonObject *outs = object_member(signature, "outputs", "signature", false)) {
      std::vector<std::string> keys;
      GList *members = json_object_get_members(outs);
      for (GList *m = members; m; m = m->next)
        keys.emplace_back(static_cast<const char *>(m->data));
      g_list_free(members);
      for (const std::string &key : keys) {
        JsonNode *o = json_object_get_member(outs, key.c_str());
        const std::string where = "signature output '" + tf::printable(key) + "'";
        if (!JSON_NODE_HOLDS_OBJECT(o)) fail(where + " must be an object");
        mapping.outputs.push_back(string_member(json_node_get_object(o), "name", where));
      }
    }
  }
  std::sort(mapping.outputs.begin(), mapping.outputs.end(), natural_less);
  mapping.outputs.erase(std::unique(mapping.outputs.begin(), mapping.outputs.end()),
                        mapping.outputs.end());
  mapping.source = "TensorFlow.js graph model (" + std::to_string(defs.size()) + " nodes)";
  std::string error;
  if (!tf::graph_from_nodes(std::move(defs), mapping, graph, &error)) fail(error);
}

}  // namespace

bool tfjs_graph_from_buffers(std::string_view json, const TfjsShardReader &read_shard, Graph *graph,
                             std::string *error) {
  try {
    import(json, read_shard, graph);
    if (error) error->clear();
    return true;
  } catch (const TfjsError &e) {
    if (error) *error = tf::printable(e.what());
  } catch (const std::bad_alloc &) {
    if (error) *error = "out of memory reading the TensorFlow.js model";
  }
  return false;
}

bool read_tfjs_graph(const std::string &json_path, Graph *graph, std::string *error) {
  std::string local;
  if (!error) error = &local;
  std::string json;
  if (!read_regular_file(json_path, &json, error, kMaxJsonBytes)) {
    *error = "TensorFlow.js model: " + *error;
    return false;
  }
  const std::filesystem::path dir = std::filesystem::path(json_path).parent_path();
  auto shard_reader = [&](const std::string &path, std::size_t max_bytes, std::string *bytes,
                          std::string *err) {
    return read_regular_file((dir / path).string(), bytes, err, max_bytes);
  };
  std::string detail;
  if (!tfjs_graph_from_buffers(json, shard_reader, graph, &detail)) {
    *error = "TensorFlow.js model '" + json_path + "': " + detail;
    return false;
  }
  graph->source += " '" + json_path + "'";
  error->clear();
  return true;
}

}  // namespace pose::net
