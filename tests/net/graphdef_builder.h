// Writes small TensorFlow GraphDef binaries for the importer tests: the
// protobuf wire format by hand (field numbers from TensorFlow's public
// graph.proto, node_def.proto, attr_value.proto, tensor.proto,
// tensor_shape.proto), so the tests need no protobuf library either.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace pose_test {

class Proto {
 public:
  Proto &varint_field(int field, std::uint64_t v) {
    key(field, 0);
    varint(v);
    return *this;
  }
  Proto &fixed32_field(int field, float f) {
    key(field, 5);
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
    return *this;
  }
  Proto &bytes_field(int field, const std::string &b) {
    key(field, 2);
    varint(b.size());
    bytes_ += b;
    return *this;
  }
  Proto &message(int field, const Proto &m) { return bytes_field(field, m.str()); }
  const std::string &str() const { return bytes_; }

 private:
  void key(int field, int wire) { varint(static_cast<std::uint64_t>(field) << 3 | wire); }
  void varint(std::uint64_t v) {
    do {
      std::uint8_t b = v & 0x7f;
      v >>= 7;
      if (v) b |= 0x80;
      bytes_.push_back(static_cast<char>(b));
    } while (v);
  }
  std::string bytes_;
};

inline Proto tf_shape(const std::vector<std::int64_t> &dims) {
  Proto s;
  for (std::int64_t d : dims) s.message(2, Proto().varint_field(1, static_cast<std::uint64_t>(d)));
  return s;
}

// TensorProto with float tensor_content (dtype DT_FLOAT = 1).
inline Proto tf_float_tensor(const std::vector<std::int64_t> &dims, const std::vector<float> &v) {
  std::string content(v.size() * 4, '\0');
  // An empty tensor has no data pointer, and memcpy from null is undefined.
  if (!v.empty()) std::memcpy(content.data(), v.data(), content.size());
  return Proto().varint_field(1, 1).message(2, tf_shape(dims)).bytes_field(4, content);
}

// TensorProto with int_val (dtype DT_INT32 = 3), packed.
inline Proto tf_int_tensor(const std::vector<std::int64_t> &dims, const std::vector<int> &v) {
  Proto packed;
  std::string raw;
  for (int x : v) {
    std::uint64_t u = static_cast<std::uint64_t>(static_cast<std::int64_t>(x));
    do {
      std::uint8_t b = u & 0x7f;
      u >>= 7;
      if (u) b |= 0x80;
      raw.push_back(static_cast<char>(b));
    } while (u);
  }
  return Proto().varint_field(1, 3).message(2, tf_shape(dims)).bytes_field(7, raw);
}

class TfNode {
 public:
  TfNode(const std::string &name, const std::string &op) {
    p_.bytes_field(1, name).bytes_field(2, op);
  }
  TfNode &input(const std::string &in) {
    p_.bytes_field(3, in);
    return *this;
  }
  TfNode &attr(const std::string &key, const Proto &value) {
    p_.message(5, Proto().bytes_field(1, key).message(2, value));
    return *this;
  }
  TfNode &attr_s(const std::string &key, const std::string &s) {
    return attr(key, Proto().bytes_field(2, s));
  }
  TfNode &attr_i(const std::string &key, std::int64_t i) {
    return attr(key, Proto().varint_field(3, static_cast<std::uint64_t>(i)));
  }
  TfNode &attr_f(const std::string &key, float f) { return attr(key, Proto().fixed32_field(4, f)); }
  TfNode &attr_b(const std::string &key, bool b) { return attr(key, Proto().varint_field(5, b)); }
  TfNode &attr_type(const std::string &key, int t) { return attr(key, Proto().varint_field(6, t)); }
  TfNode &attr_ints(const std::string &key, const std::vector<int> &v) {
    Proto list;
    for (int x : v) list.varint_field(3, static_cast<std::uint64_t>(static_cast<std::int64_t>(x)));
    return attr(key, Proto().message(1, list));
  }
  TfNode &attr_shape(const std::string &key, const std::vector<std::int64_t> &dims) {
    return attr(key, Proto().message(7, tf_shape(dims)));
  }
  TfNode &attr_tensor(const std::string &key, const Proto &tensor) {
    return attr(key, Proto().message(8, tensor));
  }
  const Proto &proto() const { return p_; }

 private:
  Proto p_;
};

class GraphDefBuilder {
 public:
  TfNode &node(const std::string &name, const std::string &op) {
    nodes_.emplace_back(name, op);
    return nodes_.back();
  }
  TfNode &placeholder(const std::string &name, int channels) {
    return node(name, "Placeholder")
        .attr_type("dtype", 1)
        .attr_shape("shape", {-1, -1, -1, channels});
  }
  TfNode &const_floats(const std::string &name, const std::vector<std::int64_t> &dims,
                       const std::vector<float> &v) {
    return node(name, "Const").attr_type("dtype", 1).attr_tensor("value", tf_float_tensor(dims, v));
  }
  TfNode &const_ints(const std::string &name, const std::vector<std::int64_t> &dims,
                     const std::vector<int> &v) {
    return node(name, "Const").attr_type("dtype", 3).attr_tensor("value", tf_int_tensor(dims, v));
  }
  TfNode &conv(const std::string &name, const std::string &x, const std::string &w, int stride,
               const std::string &padding = "SAME", bool depthwise = false) {
    return node(name, depthwise ? "DepthwiseConv2dNative" : "Conv2D")
        .input(x)
        .input(w)
        .attr_s("data_format", "NHWC")
        .attr_s("padding", padding)
        .attr_ints("strides", {1, stride, stride, 1})
        .attr_ints("dilations", {1, 1, 1, 1});
  }
  std::string finish() const {
    Proto g;
    for (const TfNode &n : nodes_) g.message(1, n.proto());
    return g.str();
  }

 private:
  std::vector<TfNode> nodes_;
};

}  // namespace pose_test
