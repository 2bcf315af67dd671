#include "pose/net/onednn_engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <memory>
#include <tuple>
#include <unordered_map>

#ifdef POSE_HAVE_ONEDNN
#include <omp.h>

#include <dnnl.hpp>
#include <dnnl_debug.h>
#endif

namespace pose::net {

const char *precision_name(Precision p) {
  switch (p) {
    case Precision::kAuto:
      return "auto";
    case Precision::kFp32:
      return "fp32";
    case Precision::kBf16:
      return "bf16";
    case Precision::kInt8:
      return "int8";
  }
  return "?";
}

bool has_activation_ranges(const Graph &graph) {
  int convs = 0, quantized = 0;
  for (const Node &n : graph.nodes) {
    if (n.op != OpKind::kConvolution) continue;
    ++convs;
    if (n.input_range.valid) ++quantized;
  }
  // A quantized model quantises (nearly) every convolution's input; a model
  // with weight-only quantisation has no activation ranges at all.
  return convs > 0 && quantized * 2 > convs;
}

Precision auto_precision(const Graph &graph) {
  // Only where the quantisation is the model's arithmetic (the INT8 IR, whose
  // preset emulates it on OpenCV DNN and whose AP was measured that way); a
  // TFLite uint8 model's ranges are kept but its float run stays the default.
  return has_activation_ranges(graph) && graph.emulate_quantization ? Precision::kInt8
                                                                    : Precision::kFp32;
}

#ifndef POSE_HAVE_ONEDNN

bool onednn_built() { return false; }

bool onednn_supports(Precision, std::string *why) {
  if (why) *why = "gst-pose was built without oneDNN (install libdnnl-dev and reconfigure)";
  return false;
}

struct OneDnnEngine::Impl {};
OneDnnEngine::OneDnnEngine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OneDnnEngine::~OneDnnEngine() = default;
std::unique_ptr<OneDnnEngine> OneDnnEngine::create(const Graph &, int, int, const Options &,
                                                   std::string *error) {
  onednn_supports(Precision::kFp32, error);
  return nullptr;
}
bool OneDnnEngine::forward(const float *, float *, std::string *error) {
  return onednn_supports(Precision::kFp32, error);
}
bool OneDnnEngine::forward_profiled(const float *, float *, std::vector<StepProfile> *,
                                    std::string *error) {
  return onednn_supports(Precision::kFp32, error);
}
int OneDnnEngine::input_channels() const { return 0; }
int OneDnnEngine::output_channels() const { return 0; }
int OneDnnEngine::output_height() const { return 0; }
int OneDnnEngine::output_width() const { return 0; }
Precision OneDnnEngine::precision() const { return Precision::kFp32; }
std::string OneDnnEngine::describe() const { return "oneDNN (not built)"; }

#else  // POSE_HAVE_ONEDNN

namespace {

using dnnl::memory;
using tag = dnnl::memory::format_tag;
using dt = dnnl::memory::data_type;

bool fail(std::string *error, const std::string &what) {
  if (error) *error = what;
  return false;
}

std::string node_label(const Graph &g, int id) {
  return "node " + std::to_string(id) + " '" + g.nodes[id].name + "'";
}

std::string md_string(const memory::desc &md) {
  // Data type, dims, strides and inner blocks (what tells layouts apart).
  std::string s = dnnl_dt2str(md.data.data_type);
  const auto &b = md.data.format_desc.blocking;
  s += " dims";
  for (int i = 0; i < md.data.ndims; ++i) s += " " + std::to_string(md.data.dims[i]);
  s += " strides";
  for (int i = 0; i < md.data.ndims; ++i) s += " " + std::to_string(b.strides[i]);
  for (int i = 0; i < b.inner_nblks; ++i)
    s += " block" + std::to_string(b.inner_idxs[i]) + ":" + std::to_string(b.inner_blks[i]);
  return s;
}

bool isa_at_least(dnnl_cpu_isa_t want) {
  const auto have = static_cast<unsigned>(dnnl_get_effective_cpu_isa());
  return (have & static_cast<unsigned>(want)) == static_cast<unsigned>(want);
}

const char *isa_name() {
  if (isa_at_least(dnnl_cpu_isa_avx512_core_amx)) return "avx512_core_amx";
  if (isa_at_least(dnnl_cpu_isa_avx512_core_bf16)) return "avx512_core_bf16";
  if (isa_at_least(dnnl_cpu_isa_avx512_core_vnni)) return "avx512_core_vnni";
  if (isa_at_least(dnnl_cpu_isa_avx512_core)) return "avx512_core";
  if (isa_at_least(dnnl_cpu_isa_avx2)) return "avx2";
  return "sse41";
}

// One entry of a fused chain after a convolution/binary: an activation or the
// residual sum (in that order of application).
struct PostOp {
  bool sum = false;
  Activation act;
};

// A unit of work after the graph-level fusions: a node, plus what was fused
// into it.
struct Op {
  int node = -1;                     // the node giving the attributes
  std::vector<float> weights, bias;  // convolutions: possibly folded copies
  int sum_value = -1;                // convolution + Add: the other operand's node
  int src_node = -1;                 // convolutions: the input's node, if not inputs[0]
  std::vector<PostOp> post;          // applied in order after the op itself
};

// PReLU's slopes for a post-op, and where they go at execution: oneDNN takes
// them as DNNL_ARG_ATTR_MULTIPLE_POST_OP(index) | DNNL_ARG_WEIGHTS, f32 plain
// (one value, or one per channel: mask 1 << 1).
memory prelu_slopes(const dnnl::engine &eng, const Activation &a, int channels) {
  const bool one = a.slope.size() == 1;
  memory m(memory::desc({1, one ? 1 : channels, 1, 1}, dt::f32, tag::nchw), eng);
  std::memcpy(m.get_data_handle(), a.slope.data(), a.slope.size() * sizeof(float));
  return m;
}

// Appends activation `a` to the post-ops; a PReLU's slopes are added to
// *args (the step's constant arguments).
bool append_eltwise(dnnl::post_ops &po, const Activation &a, const dnnl::engine *eng = nullptr,
                    int channels = 0, std::vector<std::pair<int, memory> > *args = nullptr) {
  switch (a.kind) {
    case ActivationKind::kPrelu: {
      if (!eng || !args) return false;
      const int index = po.len();
      po.append_prelu(a.slope.size() == 1 ? 0 : 1 << 1);
      args->emplace_back(DNNL_ARG_ATTR_MULTIPLE_POST_OP(index) | DNNL_ARG_WEIGHTS,
                         prelu_slopes(*eng, a, channels));
      return true;
    }
    case ActivationKind::kNone:
      return true;
    case ActivationKind::kRelu:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_relu, 0.f, 0.f);
      return true;
    case ActivationKind::kClip:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_clip, a.lo, a.hi);
      return true;
    case ActivationKind::kElu:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_elu, a.alpha, 0.f);
      return true;
    case ActivationKind::kSigmoid:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_logistic, 0.f, 0.f);
      return true;
    case ActivationKind::kTanh:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_tanh, 0.f, 0.f);
      return true;
  }
  return false;
}

void eltwise_of(const Activation &a, dnnl::algorithm *alg, float *alpha, float *beta) {
  *alpha = 0.f;
  *beta = 0.f;
  switch (a.kind) {
    case ActivationKind::kNone:
      *alg = dnnl::algorithm::eltwise_linear;
      *alpha = 1.f;
      break;
    case ActivationKind::kRelu:
      *alg = dnnl::algorithm::eltwise_relu;
      break;
    case ActivationKind::kClip:
      *alg = dnnl::algorithm::eltwise_clip;
      *alpha = a.lo;
      *beta = a.hi;
      break;
    case ActivationKind::kElu:
      *alg = dnnl::algorithm::eltwise_elu;
      *alpha = a.alpha;
      break;
    case ActivationKind::kSigmoid:
      *alg = dnnl::algorithm::eltwise_logistic;
      break;
    case ActivationKind::kTanh:
      *alg = dnnl::algorithm::eltwise_tanh;
      break;
    case ActivationKind::kPrelu:  // a prelu primitive, not an eltwise (the caller's)
      *alg = dnnl::algorithm::eltwise_linear;
      *alpha = 1.f;
      break;
  }
}

// CPU time of the whole process: a step's cost on all its threads, and
// independent of other processes competing for the cores.
double process_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

// `c`: the channel of v (PReLU's slope).
float apply_activation(const Activation &a, float v, int c) {
  switch (a.kind) {
    case ActivationKind::kNone:
      return v;
    case ActivationKind::kRelu:
      return v > 0.f ? v : 0.f;
    case ActivationKind::kClip:
      return std::min(std::max(v, a.lo), a.hi);
    case ActivationKind::kElu:
      return v > 0.f ? v : a.alpha * (std::exp(v) - 1.f);
    case ActivationKind::kSigmoid:
      return 1.f / (1.f + std::exp(-v));
    case ActivationKind::kTanh:
      return std::tanh(v);
    case ActivationKind::kPrelu:
      return v > 0.f ? v : v * a.slope[a.slope.size() == 1 ? 0 : c];
  }
  return v;
}

// Sample positions of a resize along one axis (kAsymmetric / kAlignCorners /
// kHalfPixel), as two source indices and the weight of the second.
void resize_axis(int in, int out, ResizeCoordinates mode, bool bilinear, std::vector<int> *i0,
                 std::vector<int> *i1, std::vector<float> *w1) {
  i0->resize(out);
  i1->resize(out);
  w1->resize(out);
  const float scale = static_cast<float>(out) / in;
  for (int o = 0; o < out; ++o) {
    float x = 0.f;
    switch (mode) {
      case ResizeCoordinates::kAsymmetric:
        x = o / scale;
        break;
      case ResizeCoordinates::kHalfPixel:
        x = std::max((o + 0.5f) / scale - 0.5f, 0.f);
        break;
      case ResizeCoordinates::kAlignCorners:
        x = out > 1 ? static_cast<float>(o) * (in - 1) / (out - 1) : 0.f;
        break;
    }
    if (!bilinear) {
      // Nearest: the cell that holds the sample position (floor).
      const int f = std::min(std::max(static_cast<int>(std::floor(x)), 0), in - 1);
      (*i0)[o] = (*i1)[o] = f;
      (*w1)[o] = 0.f;
      continue;
    }
    const int f = std::min(static_cast<int>(std::floor(x)), in - 1);
    (*i0)[o] = f;
    (*i1)[o] = std::min(f + 1, in - 1);
    (*w1)[o] = x - f;
  }
}

}  // namespace

bool onednn_built() { return true; }

bool onednn_supports(Precision p, std::string *why) {
  switch (p) {
    case Precision::kAuto:
    case Precision::kFp32:
      return true;
    case Precision::kBf16:
      if (isa_at_least(dnnl_cpu_isa_avx512_core_bf16)) return true;
      if (why) *why = std::string("precision=bf16 needs AVX512-BF16; this CPU has ") + isa_name();
      return false;
    case Precision::kInt8:
      if (isa_at_least(dnnl_cpu_isa_avx512_core_vnni)) return true;
      if (why) *why = std::string("precision=int8 needs AVX512-VNNI; this CPU has ") + isa_name();
      return false;
  }
  return false;
}

struct OneDnnEngine::Impl {
  struct Tensor {
    memory::desc md;
    memory mem;
    int first = -1, last = -1;  // steps that write first / read last
    bool external = false;      // the caller's input/output: not planned
  };
  struct Step {
    dnnl::primitive prim;
    bool has_prim = false;
    std::vector<std::pair<int, int> > tensor_args;  // (DNNL_ARG_*, tensor)
    std::vector<std::pair<int, memory> > const_args;
    std::function<void()> custom;
    std::string kind;
    std::int64_t macs = 0;
    std::unordered_map<int, memory> args;  // built after planning
  };

  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  dnnl::stream strm{eng};
  Options options;
  dt act = dt::f32;
  bool int8 = false;  // quantized convolutions (u8 between them where possible, else f32)
  std::vector<Tensor> tensors;
  std::vector<Step> steps;
  std::vector<std::tuple<int, memory::desc, int> > converted;  // (tensor, md) -> tensor
  int input_tensor = -1, output_tensor = -1;
  int in_c = 0, out_c = 0, out_h = 0, out_w = 0;
  std::vector<std::unique_ptr<char[], void (*)(char *)> > buffers;
  memory scratchpad;
  size_t scratch_bytes = 0;
  dnnl::primitive_attr base_attr;  // no post-ops, user scratchpad: never modified

  Impl() { base_attr = fresh_attr(); }

  // A new attribute object each time: dnnl::primitive_attr is a shared handle,
  // so setting post-ops on a copy would change every primitive's attributes.
  static dnnl::primitive_attr fresh_attr() {
    dnnl::primitive_attr a;
    a.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    return a;
  }

  int add_tensor(const memory::desc &md, bool external = false) {
    Tensor t;
    t.md = md;
    t.external = external;
    t.mem = memory(md, eng, DNNL_MEMORY_NONE);
    tensors.push_back(std::move(t));
    return static_cast<int>(tensors.size()) - 1;
  }

  void note_scratch(const memory::desc &md) {
    scratch_bytes = std::max(scratch_bytes, md.get_size());
  }

  Step &add_step(dnnl::primitive prim, const std::string &kind) {
    Step s;
    s.prim = std::move(prim);
    s.has_prim = true;
    s.kind = kind;
    steps.push_back(std::move(s));
    return steps.back();
  }

  void use(Step &s, int arg, int tensor, bool writes) {
    s.tensor_args.emplace_back(arg, tensor);
    const int idx = static_cast<int>(steps.size()) - 1;
    Tensor &t = tensors[tensor];
    if (writes && t.first < 0) t.first = idx;
    t.last = std::max(t.last, idx);
    if (!writes && t.first < 0) t.first = idx;
  }

  // Copies `src` into `dst` with a reorder (layout and data type conversion).
  void add_reorder(int src, int dst, const std::string &kind = "reorder") {
    dnnl::reorder::primitive_desc pd;
    try {
      pd = dnnl::reorder::primitive_desc(eng, tensors[src].md, eng, tensors[dst].md, base_attr);
    } catch (const dnnl::error &e) {
      throw std::runtime_error("no reorder from " + md_string(tensors[src].md) + " to " +
                               md_string(tensors[dst].md));
    }
    note_scratch(pd.scratchpad_desc());
    Step &s = add_step(dnnl::reorder(pd), kind);
    use(s, DNNL_ARG_FROM, src, false);
    use(s, DNNL_ARG_TO, dst, true);
  }

  // Tensor `t` in layout `want`: itself, or a reordered copy (made once).
  int as(int t, const memory::desc &want) {
    if (tensors[t].md == want) return t;
    for (auto &[from, md, to] : converted)
      if (from == t && md == want) return to;
    const int c = add_tensor(want);
    add_reorder(t, c);
    converted.emplace_back(t, want, c);
    return c;
  }

  memory const_memory(const memory::desc &md, const void *data) {
    memory m(md, eng);
    std::memcpy(m.get_data_handle(), data, md.get_size());
    return m;
  }

  // Plans the intermediate tensors into shared buffers by lifetime and
  // allocates them (the only allocation of activations).
  void plan_memory() {
    struct Buffer {
      size_t bytes = 0;
      int free_after = -1;  // the last step that reads the tensor in it
    };
    std::vector<Buffer> pool;
    std::vector<int> order;
    for (size_t i = 0; i < tensors.size(); ++i)
      if (!tensors[i].external && tensors[i].first >= 0) order.push_back(static_cast<int>(i));
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return tensors[a].first < tensors[b].first; });
    std::vector<int> assigned(tensors.size(), -1);
    for (int t : order) {
      const size_t need = tensors[t].md.get_size();
      int best = -1;
      for (size_t b = 0; b < pool.size(); ++b) {
        if (pool[b].free_after >= tensors[t].first) continue;
        if (best < 0) {
          best = static_cast<int>(b);
          continue;
        }
        // Best fit among those big enough, else the biggest (it grows).
        const bool fits = pool[b].bytes >= need, best_fits = pool[best].bytes >= need;
        if ((fits && (!best_fits || pool[b].bytes < pool[best].bytes)) ||
            (!fits && !best_fits && pool[b].bytes > pool[best].bytes))
          best = static_cast<int>(b);
      }
      if (best < 0) {
        pool.push_back({});
        best = static_cast<int>(pool.size()) - 1;
      }
      pool[best].bytes = std::max(pool[best].bytes, need);
      pool[best].free_after = tensors[t].last;
      assigned[t] = best;
    }
    auto alloc = [](size_t bytes) {
      return std::unique_ptr<char[], void (*)(char *)>(
          static_cast<char *>(std::aligned_alloc(64, (std::max<size_t>(bytes, 64) + 63) / 64 * 64)),
          [](char *p) { std::free(p); });
    };
    for (const Buffer &b : pool) buffers.push_back(alloc(b.bytes));
    for (size_t t = 0; t < tensors.size(); ++t)
      if (assigned[t] >= 0) tensors[t].mem.set_data_handle(buffers[assigned[t]].get());
    if (scratch_bytes > 0) {
      buffers.push_back(alloc(scratch_bytes));
      scratchpad = memory({{static_cast<memory::dim>(scratch_bytes)}, dt::u8, tag::a}, eng,
                          buffers.back().get());
    }
    for (Step &s : steps) {
      if (!s.has_prim) continue;
      for (auto &[arg, t] : s.tensor_args) s.args[arg] = tensors[t].mem;
      for (auto &[arg, m] : s.const_args) s.args[arg] = m;
      if (scratch_bytes > 0) s.args[DNNL_ARG_SCRATCHPAD] = scratchpad;
    }
  }

  bool run(const float *input, float *output, std::vector<StepProfile> *profile,
           std::string *error) {
    if (options.threads > 0) omp_set_num_threads(options.threads);
    try {
      tensors[input_tensor].mem.set_data_handle(const_cast<float *>(input));
      tensors[output_tensor].mem.set_data_handle(output);
      for (Step &s : steps) {
        const double t0 = profile ? process_cpu_seconds() : 0.0;
        if (s.has_prim) {
          s.prim.execute(strm, s.args);
          if (profile) strm.wait();
        } else {
          strm.wait();
          s.custom();
        }
        if (profile) {
          const double sec = process_cpu_seconds() - t0;
          auto it = std::find_if(profile->begin(), profile->end(),
                                 [&](const StepProfile &p) { return p.kind == s.kind; });
          if (it == profile->end()) {
            profile->push_back({s.kind, 0, 0.0, 0});
            it = profile->end() - 1;
          }
          it->seconds += sec;
          it->count += 1;
          it->macs += s.macs;
        }
      }
      strm.wait();
    } catch (const dnnl::error &e) {
      return fail(error, std::string("oneDNN forward failed: ") + e.what());
    }
    return true;
  }

  // `t` (f32) rounded to the grid of `range` as FakeQuantize does:
  // q = round((clamp(x, lo_c, hi_c) - lo_c) / step_c), written as u8 q (to_u8)
  // or as the float lo_c + step_c * q, channels-last. Made once per (tensor,
  // range, kind) and shared by the convolutions that read it.
  struct Quantized {
    int from;
    QuantRange range;
    bool to_u8;
    int to;
  };
  std::vector<Quantized> quantized_cache;

  int quantized(int t, const QuantRange &range, int c, int h, int w, bool to_u8) {
    for (const Quantized &q : quantized_cache)
      if (q.from == t && q.to_u8 == to_u8 && same_range(q.range, range)) return q.to;
    const memory::dims dims{1, c, h, w};
    const int src = as(t, memory::desc(dims, dt::f32, tag::nhwc));
    const int dst = add_tensor(memory::desc(dims, to_u8 ? dt::u8 : dt::f32, tag::nhwc));
    Step st;
    st.kind = to_u8 ? "quantize u8" : "quantize f32";
    steps.push_back(std::move(st));
    Step &s = steps.back();
    use(s, 0, src, false);
    use(s, 0, dst, true);
    auto lo = std::make_shared<std::vector<float> >(c),
         inv = std::make_shared<std::vector<float> >(c),
         step = std::make_shared<std::vector<float> >(c);
    const float top = static_cast<float>(range.levels - 1);
    for (int k = 0; k < c; ++k) {
      const float l = range.channel_lo.empty() ? range.lo : range.channel_lo[k];
      const float hi = range.channel_hi.empty() ? range.hi : range.channel_hi[k];
      (*lo)[k] = l;
      (*step)[k] = (hi - l) / top;
      (*inv)[k] = hi > l ? top / (hi - l) : 0.f;
    }
    // Few channels (the 3 of the first convolution's input): the per-channel
    // factors repeated over 16 pixels, so that the inner loop runs over 16 x c
    // contiguous values and vectorises (a 3-value inner loop does not: 2.2 ms
    // of CPU per forward at 656x368, measured with BM_Layers).
    const int group = c < 16 ? 16 : 1, run = c * group;
    for (auto *v : {lo.get(), inv.get(), step.get()}) {
      v->resize(run);
      for (int k = c; k < run; ++k) (*v)[k] = (*v)[k - c];
    }
    const size_t pixels = static_cast<size_t>(h) * w, runs = pixels / group,
                 tail = (pixels % group) * c;
    memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
    s.custom = [=]() {
      const float *__restrict x = static_cast<const float *>(src_mem.get_data_handle());
      const float *__restrict l = lo->data(), *__restrict iv = inv->data(),
                              *__restrict sp = step->data();
      // Two loops, so that each inner loop vectorises (clamp, +0.5, truncate).
      // Runs of `run` values (c channels x group pixels), then the tail.
      if (to_u8) {
        std::uint8_t *__restrict out = static_cast<std::uint8_t *>(dst_mem.get_data_handle());
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i <= runs; ++i) {
          const float *__restrict row = x + i * run;
          std::uint8_t *__restrict o = out + i * run;
          const int n = i < runs ? run : static_cast<int>(tail);
#pragma omp simd
          for (int k = 0; k < n; ++k) {
            const float v = std::min(std::max((row[k] - l[k]) * iv[k], 0.f), top);
            o[k] = static_cast<std::uint8_t>(static_cast<int>(v + 0.5f));
          }
        }
      } else {
        float *__restrict out = static_cast<float *>(dst_mem.get_data_handle());
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i <= runs; ++i) {
          const float *__restrict row = x + i * run;
          float *__restrict o = out + i * run;
          const int n = i < runs ? run : static_cast<int>(tail);
#pragma omp simd
          for (int k = 0; k < n; ++k) {
            const float v = std::min(std::max((row[k] - l[k]) * iv[k], 0.f), top);
            o[k] = l[k] + sp[k] * static_cast<float>(static_cast<int>(v + 0.5f));
          }
        }
      }
    };
    quantized_cache.push_back({t, range, to_u8, dst});
    return dst;
  }

  bool build(const Graph &graph, int in_w, int in_h, std::string *error);
};

bool OneDnnEngine::Impl::build(const Graph &g, int in_w, int in_h, std::string *error) {
  std::vector<int> hs, ws;
  if (!infer_sizes(g, in_h, in_w, &hs, &ws, error)) return false;
  const int n_nodes = static_cast<int>(g.nodes.size());

  // --- Graph-level fusion into Ops -----------------------------------------
  std::vector<int> consumers(n_nodes, 0);
  for (const Node &n : g.nodes)
    for (int in : n.inputs) ++consumers[in];
  ++consumers[g.output];
  // Convolutions whose only consumer is an Add: executed at the Add with a
  // sum post-op (the other operand copied into the output first).
  std::vector<int> add_of_conv(n_nodes, -1);
  for (int id = 0; id < n_nodes; ++id) {
    const Node &n = g.nodes[id];
    if (n.op != OpKind::kAdd || n.inputs[0] == n.inputs[1]) continue;
    for (int k = 1; k >= 0; --k) {  // prefer the second operand (the later branch)
      const int c = n.inputs[k];
      // Only without an activation of its own: oneDNN 2.6 computes an
      // eltwise post-op in front of a sum wrongly (measured: 24 % of the
      // range off on clamped projections; test ChainedClampedResiduals).
      if (g.nodes[c].op == OpKind::kConvolution && consumers[c] == 1 && add_of_conv[c] < 0 &&
          g.nodes[c].activation.kind == ActivationKind::kNone) {
        add_of_conv[c] = id;
        break;
      }
    }
  }
  // A depthwise 1x1 convolution (a per-channel scale and shift: the PINTO
  // models' separable convolutions end with one before each pointwise
  // convolution) whose only reader is an unpadded convolution: folded into
  // that reader, exactly, since sum_i w_oi (s_i x_i + b_i) + c_o =
  // sum_i (w_oi s_i) x_i + (c_o + sum_i w_oi b_i). Padding would read the
  // scaled value as 0, not b_i, so padded readers keep it. Not in INT8: the
  // reader quantises the scaled value with its own range.
  std::vector<int> scale_of_reader(n_nodes, -1);  // reader conv -> the folded scale
  std::vector<bool> folded_forward(n_nodes, false);
  for (int id = 0; id < n_nodes && !int8; ++id) {
    const Node &m = g.nodes[id];
    if (m.op != OpKind::kConvolution || m.groups != 1) continue;
    const int sid = m.inputs[0];
    const Node &sn = g.nodes[sid];
    const int c = sn.channels;
    // (c > 1: a one-channel scale would also count as a reader of another.)
    if (sn.op != OpKind::kConvolution || sid == g.output || consumers[sid] != 1 || c < 2 ||
        sn.groups != c || g.nodes[sn.inputs[0]].channels != c || sn.kernel_h != 1 ||
        sn.kernel_w != 1 || sn.stride_h != 1 || sn.stride_w != 1 ||
        sn.activation.kind != ActivationKind::kNone || sn.weights.size() != static_cast<size_t>(c))
      continue;
    int t, l, b, r;
    resolve_padding(sn, hs[sn.inputs[0]], ws[sn.inputs[0]], &t, &l, &b, &r);
    if (t || l || b || r) continue;
    resolve_padding(m, hs[sid], ws[sid], &t, &l, &b, &r);
    if (t || l || b || r) continue;
    scale_of_reader[id] = sid;
    folded_forward[sid] = true;
  }
  std::vector<Op> ops;
  std::vector<int> op_of(n_nodes, -1);  // node -> op holding its value
  for (int id = 0; id < n_nodes; ++id) {
    const Node &n = g.nodes[id];
    auto emit = [&](int node) {
      Op op;
      op.node = node;
      const Node &src = g.nodes[node];
      if (src.op == OpKind::kConvolution) {
        op.weights = src.weights;
        op.bias = src.bias;
        if (const int sid = scale_of_reader[node]; sid >= 0) {
          const Node &sn = g.nodes[sid];
          const int c = sn.channels, oc = src.channels;
          const size_t k_hw = static_cast<size_t>(src.kernel_h) * src.kernel_w;
          if (op.bias.empty()) op.bias.assign(oc, 0.f);
          for (int o = 0; o < oc; ++o) {
            double shift = 0.0;
            for (int i = 0; i < c; ++i)
              for (size_t k = 0; k < k_hw; ++k) {
                float &w = op.weights[(static_cast<size_t>(o) * c + i) * k_hw + k];
                if (!sn.bias.empty()) shift += static_cast<double>(w) * sn.bias[i];
                w *= sn.weights[i];
              }
            op.bias[o] += static_cast<float>(shift);
          }
          op.src_node = sn.inputs[0];
        }
        if (src.activation.kind != ActivationKind::kNone)
          op.post.push_back({false, src.activation});
      } else if (src.op == OpKind::kChannelAffine || src.op == OpKind::kAdd ||
                 src.op == OpKind::kMeanVarianceNorm) {
        if (src.activation.kind != ActivationKind::kNone)
          op.post.push_back({false, src.activation});
      }
      ops.push_back(std::move(op));
      return static_cast<int>(ops.size()) - 1;
    };
    switch (n.op) {
      case OpKind::kConvolution:
        if (add_of_conv[id] >= 0 || folded_forward[id]) break;  // emitted at its Add / reader
        op_of[id] = emit(id);
        break;
      case OpKind::kAdd: {
        int conv = -1;
        for (int in : n.inputs)
          if (add_of_conv[in] == id) conv = in;
        if (conv < 0) {
          op_of[id] = emit(id);
          break;
        }
        const int o = emit(conv);
        ops[o].sum_value = n.inputs[0] == conv ? n.inputs[1] : n.inputs[0];
        ops[o].post.push_back({true, {}});
        if (n.activation.kind != ActivationKind::kNone)
          ops[o].post.push_back({false, n.activation});
        op_of[conv] = op_of[id] = o;
        break;
      }
      case OpKind::kChannelAffine: {
        // After a convolution with nothing fused: folded into its weights.
        const int in = n.inputs[0];
        const int p = op_of[in];
        if (p >= 0 && consumers[in] == 1 && in != g.output &&
            g.nodes[ops[p].node].op == OpKind::kConvolution && ops[p].post.empty()) {
          Op &op = ops[p];
          const int oc = g.nodes[op.node].channels;
          const size_t per = op.weights.size() / oc;
          if (op.bias.empty()) op.bias.assign(oc, 0.f);
          for (int o = 0; o < oc; ++o) {
            const float s = n.scale.empty() ? 1.f : n.scale[n.scale.size() == 1 ? 0 : o];
            const float b = n.shift.empty() ? 0.f : n.shift[n.shift.size() == 1 ? 0 : o];
            for (size_t k = 0; k < per; ++k) op.weights[o * per + k] *= s;
            op.bias[o] = op.bias[o] * s + b;
          }
          if (n.activation.kind != ActivationKind::kNone) op.post.push_back({false, n.activation});
          op_of[id] = p;
          break;
        }
        op_of[id] = emit(id);
        break;
      }
      case OpKind::kActivation: {
        const int in = n.inputs[0];
        const int p = op_of[in];
        const OpKind pk = p >= 0 ? g.nodes[ops[p].node].op : OpKind::kInput;
        if (p >= 0 && consumers[in] == 1 &&
            (pk == OpKind::kConvolution || pk == OpKind::kChannelAffine || pk == OpKind::kAdd ||
             pk == OpKind::kMeanVarianceNorm)) {
          ops[p].post.push_back({false, n.activation});
          op_of[id] = p;
          break;
        }
        op_of[id] = emit(id);
        break;
      }
      default:
        op_of[id] = emit(id);
        break;
    }
  }

  // --- Primitives ----------------------------------------------------------
  std::vector<int> tensor_of_op(ops.size(), -1);
  auto value = [&](int node) { return tensor_of_op[op_of[node]]; };
  auto dims4 = [&](int c, int h, int w) { return memory::dims{1, c, h, w}; };
  auto f32_plain = [&](int c, int h, int w) {
    return memory::desc(dims4(c, h, w), dt::f32, tag::nchw);
  };
  // The one zero-based per-tensor range every reader of op `oi`'s value
  // quantises it with, when all its readers are such convolutions (else null).
  auto consumers_range = [&](size_t oi) -> const QuantRange * {
    if (op_of[g.output] == static_cast<int>(oi)) return nullptr;
    const QuantRange *r = nullptr;
    for (int m = 0; m < n_nodes; ++m) {
      if (op_of[m] == static_cast<int>(oi)) continue;  // fused into the op itself
      const Node &mn = g.nodes[m];
      for (int in : mn.inputs) {
        if (op_of[in] != static_cast<int>(oi)) continue;
        if (mn.op != OpKind::kConvolution || in != mn.inputs[0] || !mn.input_range.valid)
          return nullptr;
        if (mn.input_range.channel_lo.empty()
                ? mn.input_range.lo != 0.f
                : mn.input_range.lo != 0.f ||
                      mn.input_range.channel_lo.size() != static_cast<size_t>(g.nodes[in].channels))
          return nullptr;  // (per channel, lo is the smallest channel_lo)
        if (r && !same_range(*r, mn.input_range)) return nullptr;
        r = &mn.input_range;
      }
    }
    return r;
  };

  // Activation `a` of tensor `src` (of `c` channels) as a step of its own:
  // a prelu primitive, or an eltwise one. Returns the output tensor.
  auto activation_step = [&](int src, const Activation &a, int c) {
    if (a.kind == ActivationKind::kPrelu) {
      memory slopes = prelu_slopes(eng, a, c);
      const memory::desc w_md = slopes.get_desc();
      dnnl::prelu_forward::desc d(dnnl::prop_kind::forward_inference, tensors[src].md, w_md);
      dnnl::prelu_forward::primitive_desc pd(d, base_attr, eng);
      note_scratch(pd.scratchpad_desc());
      memory w = slopes;
      if (!(pd.weights_desc() == w_md)) {
        w = memory(pd.weights_desc(), eng);
        dnnl::reorder(slopes, w).execute(strm, slopes, w);
        strm.wait();
      }
      const int dst = add_tensor(pd.dst_desc());
      Step &s = add_step(dnnl::prelu_forward(pd), "prelu");
      use(s, DNNL_ARG_SRC, src, false);
      s.const_args.emplace_back(DNNL_ARG_WEIGHTS, w);
      use(s, DNNL_ARG_DST, dst, true);
      return dst;
    }
    dnnl::algorithm alg = dnnl::algorithm::eltwise_linear;
    float alpha, beta;
    eltwise_of(a, &alg, &alpha, &beta);
    dnnl::eltwise_forward::desc d(dnnl::prop_kind::forward_inference, alg, tensors[src].md, alpha,
                                  beta);
    dnnl::eltwise_forward::primitive_desc pd(d, base_attr, eng);
    note_scratch(pd.scratchpad_desc());
    const int dst = add_tensor(pd.dst_desc());
    Step &s = add_step(dnnl::eltwise_forward(pd), "activation");
    use(s, DNNL_ARG_SRC, src, false);
    use(s, DNNL_ARG_DST, dst, true);
    return dst;
  };

  int current = g.output;
  try {
    for (size_t oi = 0; oi < ops.size(); ++oi) {
      Op &op = ops[oi];
      const int id = op.node;
      current = id;
      const Node &n = g.nodes[id];
      // The output size of the op: of the last node folded into it (same size).
      const int oh = hs[id], ow = ws[id], oc = n.channels;
      switch (n.op) {
        case OpKind::kInput: {
          in_c = n.channels;
          tensor_of_op[oi] = input_tensor = add_tensor(f32_plain(oc, in_h, in_w), true);
          break;
        }
        case OpKind::kConvolution: {
          const int in = op.src_node >= 0 ? op.src_node : n.inputs[0];
          const int ic = g.nodes[in].channels;
          const int ih = hs[in], iw = ws[in];
          int t, l, b, r;
          resolve_padding(n, ih, iw, &t, &l, &b, &r);
          const bool grouped = n.groups > 1;
          const memory::dims wdims =
              grouped ? memory::dims{n.groups, oc / n.groups, ic / n.groups, n.kernel_h, n.kernel_w}
                      : memory::dims{oc, ic, n.kernel_h, n.kernel_w};
          const memory::desc bias_md({oc}, dt::f32, tag::a);
          // INT8: the input quantised with the graph's range (per tensor or per
          // channel), u8 x s8 with per-output-channel output scales. A range
          // that is not zero-based cannot go through a padded u8 convolution
          // (the padding would read as `lo`, not 0): such a convolution (the
          // first one, those after ELU) runs in f32 on the input rounded to
          // the same grid, which is what the quantized model computes.
          const QuantRange &range = n.input_range;
          const bool quantize = int8 && range.valid && range.levels >= 2;
          bool zero_based = true;
          if (quantize) {
            if (range.channel_lo.empty()) {
              zero_based = range.lo == 0.f;
            } else {
              for (float v : range.channel_lo) zero_based = zero_based && v == 0.f;
            }
          }
          const bool padded = t > 0 || l > 0 || b > 0 || r > 0;
          // A padded convolution on a per-tensor range that is not zero-based
          // (the first one, the 3x3 after ELU) runs u8 with a source zero
          // point zp = round(-lo / step), so that oneDNN pads with real 0:
          // x = lo + step * q = step * (q - zp) + delta, delta = lo + step * zp
          // (|delta| <= step / 2; the IR's ranges put 0 within 0.05 step of
          // the grid), delta * sum(w) in the bias. Exact inside the image; at
          // the border the padded taps add delta * w (about 1e-4 of the range).
          // Not the first convolution (3 input channels, 1 % of the MACs): its
          // weights requantised to s8 moved the output (mean deviation from
          // the emulated IR 6.6e-4 against 5.7e-4 in f32; test_onednn_int8_model).
          int src_zero_point = 0;
          if (ic > 4 && quantize && !zero_based && padded && range.channel_lo.empty() &&
              range.hi > range.lo && range.levels <= 256) {
            const float zp = std::nearbyint(-range.lo * (range.levels - 1) / (range.hi - range.lo));
            if (zp >= 0.f && zp <= static_cast<float>(range.levels - 1))
              src_zero_point = static_cast<int>(zp);
          }
          // (More than 256 levels do not fit u8: those stay f32 on the rounded input.)
          const bool u8_conv =
              quantize && (zero_based || !padded || src_zero_point > 0) && range.levels <= 256;
          int src_value = value(in);
          if (quantize && !u8_conv) src_value = quantized(src_value, range, ic, ih, iw, false);
          const dt cdt = u8_conv ? dt::u8 : act;
          const memory::desc src_md(dims4(ic, ih, iw), cdt, u8_conv ? tag::nhwc : tag::any);
          const memory::desc dst_md(dims4(oc, oh, ow), u8_conv ? dt::f32 : act, tag::any);
          const memory::desc w_any(wdims, u8_conv ? dt::s8 : act, tag::any);
          const memory::desc w_user(wdims, u8_conv ? dt::s8 : dt::f32,
                                    grouped ? tag::goihw : tag::oihw);
          std::vector<float> bias = op.bias.empty() ? std::vector<float>(oc, 0.f) : op.bias;
          std::vector<std::int8_t> wq;
          std::vector<float> out_scales;
          if (u8_conv) {
            // x = lo_c + step_c * q: step_c goes into the weights (then
            // quantised symmetrically per output channel), lo_c into the bias
            // (lo_c != 0 only unpadded; padded ones with a zero point take delta).
            const int per_group_in = ic / n.groups, per_group_out = oc / n.groups;
            const size_t k_hw = static_cast<size_t>(n.kernel_h) * n.kernel_w;
            const size_t per_out = static_cast<size_t>(per_group_in) * k_hw;
            auto chan_step = [&](int c) {
              const float lo = range.channel_lo.empty() ? range.lo : range.channel_lo[c];
              const float hi = range.channel_hi.empty() ? range.hi : range.channel_hi[c];
              return (hi - lo) / static_cast<float>(range.levels - 1);
            };
            // What oneDNN's q (minus the zero point) leaves out of x: lo_c, or delta.
            auto chan_lo = [&](int c) {
              const float lo = range.channel_lo.empty() ? range.lo : range.channel_lo[c];
              return lo + chan_step(c) * static_cast<float>(src_zero_point);
            };
            std::vector<float> w_eff(op.weights.size());
            wq.resize(op.weights.size());
            out_scales.resize(oc);
            for (int o = 0; o < oc; ++o) {
              const int c0 = (o / per_group_out) * per_group_in;
              double lo_term = 0.0;
              float amax = 0.f;
              for (int i = 0; i < per_group_in; ++i)
                for (size_t k = 0; k < k_hw; ++k) {
                  const size_t at = o * per_out + i * k_hw + k;
                  lo_term += static_cast<double>(op.weights[at]) * chan_lo(c0 + i);
                  w_eff[at] = op.weights[at] * chan_step(c0 + i);
                  amax = std::max(amax, std::fabs(w_eff[at]));
                }
              const float ws_o = amax > 0.f ? amax / 127.f : 1.f;
              for (size_t k = 0; k < per_out; ++k) {
                const float v = std::nearbyint(w_eff[o * per_out + k] / ws_o);
                wq[o * per_out + k] =
                    static_cast<std::int8_t>(std::min(std::max(v, -127.f), 127.f));
              }
              out_scales[o] = ws_o;
              // oneDNN 2.x adds the bias before the output scale.
              bias[o] = static_cast<float>((bias[o] + lo_term) / ws_o);
            }
          }
          // u8 straight out when every reader is a convolution quantising
          // this value with one zero-based range: the output scale
          // takes 1/step, u8 saturation is FakeQuantize's clamp, and oneDNN's
          // conversion its rounding. Only ReLU/clip chains (scaled with it).
          const QuantRange *out_range = u8_conv ? consumers_range(oi) : nullptr;
          if (out_range) {
            for (const PostOp &p : op.post)
              if (p.sum ||
                  (p.act.kind != ActivationKind::kRelu && p.act.kind != ActivationKind::kClip &&
                   p.act.kind != ActivationKind::kNone))
                out_range = nullptr;
          }
          // Per-channel steps (a depthwise reader's range): one per output
          // channel in the output scales; a clip then has no single scaled
          // bound, but one that contains every channel's [0, hi_c] changes
          // nothing after the saturation and is left out.
          std::vector<float> out_steps;
          if (out_range) {
            const float top = static_cast<float>(out_range->levels - 1);
            const bool per_channel = !out_range->channel_lo.empty();
            for (int o = 0; o < oc; ++o)
              out_steps.push_back(per_channel
                                      ? (out_range->channel_hi[o] - out_range->channel_lo[o]) / top
                                      : (out_range->hi - out_range->lo) / top);
            for (float st_o : out_steps)
              if (!(st_o > 0.f) || out_range->levels != 256) out_range = nullptr;
            if (out_range && per_channel)
              for (const PostOp &p : op.post)
                if (p.act.kind == ActivationKind::kClip &&
                    !(p.act.lo <= 0.f && p.act.hi >= out_range->hi))
                  out_range = nullptr;
          }
          const bool per_channel_out = out_range && !out_range->channel_lo.empty();
          // The convolution with the post-ops op.post[0, n_post).
          std::vector<std::pair<int, memory> > post_args;  // PReLU slopes
          const memory::desc dst_final =
              out_range ? memory::desc(dims4(oc, oh, ow), dt::u8, tag::nhwc) : dst_md;
          auto conv_pd = [&](size_t n_post) {
            dnnl::primitive_attr attr = fresh_attr();
            if (u8_conv) {
              std::vector<float> sc = out_scales;
              if (out_range)
                for (int o = 0; o < oc; ++o) sc[o] /= out_steps[o];
              attr.set_output_scales(1 << 1, sc);
              if (src_zero_point > 0) attr.set_zero_points(DNNL_ARG_SRC, 0, {src_zero_point});
            }
            dnnl::post_ops po;
            post_args.clear();
            for (size_t k = 0; k < n_post; ++k) {
              const PostOp &p = op.post[k];
              if (p.sum) {
                po.append_sum(1.f);
              } else if (out_range && p.act.kind == ActivationKind::kClip) {
                if (!per_channel_out)
                  append_eltwise(
                      po, Activation::clip(p.act.lo / out_steps[0], p.act.hi / out_steps[0]));
              } else {
                append_eltwise(po, p.act, &eng, oc, &post_args);
              }
            }
            attr.set_post_ops(po);
            dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_inference,
                                              dnnl::algorithm::convolution_direct, src_md, w_any,
                                              bias_md, dst_final, {n.stride_h, n.stride_w},
                                              {n.dilation_h - 1, n.dilation_w - 1}, {t, l}, {b, r});
            return dnnl::convolution_forward::primitive_desc(d, attr, eng);
          };
          size_t n_post = op.post.size();
          dnnl::convolution_forward::primitive_desc pd = conv_pd(n_post);
          // oneDNN 2.6's jit convolutions take no PReLU post-op: with one, its
          // reference convolution runs (facemesh: 164 of 168 ms of CPU per
          // forward, one thread). The PReLU and what follows it then run as
          // steps of their own (a sum never follows it: see add_of_conv).
          const auto first_prelu = std::find_if(
              op.post.begin(), op.post.end(),
              [](const PostOp &p) { return !p.sum && p.act.kind == ActivationKind::kPrelu; });
          if (first_prelu != op.post.end() &&
              std::string(pd.impl_info_str()).rfind("ref", 0) == 0) {
            n_post = static_cast<size_t>(first_prelu - op.post.begin());
            for (size_t k = n_post; k < op.post.size(); ++k)
              if (op.post[k].sum) throw std::runtime_error("a residual sum after a PReLU");
            pd = conv_pd(n_post);
          }
          note_scratch(pd.scratchpad_desc());
          // Weights: reordered once into the layout the kernel wants.
          memory w_src(w_user, eng, u8_conv ? static_cast<void *>(wq.data()) : op.weights.data());
          memory w(pd.weights_desc(), eng);
          dnnl::reorder(w_src, w).execute(strm, w_src, w);
          memory bm = const_memory(bias_md, bias.data());
          strm.wait();
          const int src = u8_conv ? quantized(src_value, range, ic, ih, iw, true)
                                  : as(src_value, pd.src_desc());
          if (!(tensors[src].md == pd.src_desc()))
            throw std::runtime_error("the u8 convolution wants " + md_string(pd.src_desc()));
          const int dst = add_tensor(pd.dst_desc());
          if (op.sum_value >= 0) add_reorder(value(op.sum_value), dst, "residual copy");
          const bool dw = n.groups == ic && n.groups == oc && n.groups > 1;
          std::string kind =
              "conv " + std::to_string(n.kernel_h) + "x" + std::to_string(n.kernel_w);
          if (dw)
            kind += " dw";
          else if (n.groups > 1)
            kind += " grouped";
          if (n.stride_h > 1 || n.stride_w > 1) kind += " s" + std::to_string(n.stride_h);
          if (n.dilation_h > 1 || n.dilation_w > 1) kind += " dil";
          if (id == 1 || ic <= 4) kind = "conv first";
          if (u8_conv) kind += src_zero_point > 0 ? " u8 zp" : " u8";
          if (out_range) {
            kind += " to u8";
            // Its readers find it already quantised with their range.
            quantized_cache.push_back({dst, *out_range, true, dst});
          }
          Step &s = add_step(dnnl::convolution_forward(pd), kind);
          s.macs =
              static_cast<std::int64_t>(oh) * ow * static_cast<std::int64_t>(op.weights.size());
          use(s, DNNL_ARG_SRC, src, false);
          s.const_args.emplace_back(DNNL_ARG_WEIGHTS, w);
          s.const_args.emplace_back(DNNL_ARG_BIAS, bm);
          for (auto &a : post_args) s.const_args.push_back(a);
          use(s, DNNL_ARG_DST, dst, true);
          int out_value = dst;
          for (size_t k = n_post; k < op.post.size(); ++k)
            out_value = activation_step(out_value, op.post[k].act, oc);
          tensor_of_op[oi] = out_value;
          break;
        }
        case OpKind::kChannelAffine:
        case OpKind::kAdd: {
          const int a = value(n.inputs[0]);
          const memory::desc a_md = tensors[a].md;
          std::vector<float> scale = n.scale, shift = n.shift;
          const bool add = n.op == OpKind::kAdd;
          int b = -1;
          memory::desc b_md;
          if (add) {
            b = as(value(n.inputs[1]), a_md);
            b_md = tensors[b].md;
          } else {
            if (scale.empty() && shift.empty()) scale = {1.f};
            if (scale.empty()) std::swap(scale, shift);  // shift only: one binary add
            b_md = memory::desc({1, scale.size() == 1 ? 1 : oc, 1, 1}, dt::f32, tag::nchw);
          }
          dnnl::primitive_attr attr = fresh_attr();
          dnnl::post_ops po;
          memory shift_mem;
          const bool affine_shift = !add && !shift.empty() && !n.scale.empty();
          if (affine_shift) {
            const memory::desc s_md({1, shift.size() == 1 ? 1 : oc, 1, 1}, dt::f32, tag::nchw);
            po.append_binary(dnnl::algorithm::binary_add, s_md);
            shift_mem = const_memory(s_md, shift.data());
          }
          std::vector<std::pair<int, memory> > post_args;  // PReLU slopes
          for (const PostOp &p : op.post) append_eltwise(po, p.act, &eng, oc, &post_args);
          attr.set_post_ops(po);
          const memory::desc dst_any(dims4(oc, oh, ow), act, tag::any);
          const auto alg =
              add || n.scale.empty() ? dnnl::algorithm::binary_add : dnnl::algorithm::binary_mul;
          dnnl::binary::desc d(alg, a_md, b_md, dst_any);
          dnnl::binary::primitive_desc pd(d, attr, eng);
          note_scratch(pd.scratchpad_desc());
          const int dst = add_tensor(pd.dst_desc());
          Step &s = add_step(dnnl::binary(pd), add ? "add" : "channel affine");
          use(s, DNNL_ARG_SRC_0, a, false);
          if (add)
            use(s, DNNL_ARG_SRC_1, b, false);
          else
            s.const_args.emplace_back(DNNL_ARG_SRC_1, const_memory(b_md, scale.data()));
          if (affine_shift)
            s.const_args.emplace_back(DNNL_ARG_ATTR_MULTIPLE_POST_OP(0) | DNNL_ARG_SRC_1,
                                      shift_mem);
          for (auto &a : post_args) s.const_args.push_back(a);
          use(s, DNNL_ARG_DST, dst, true);
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kConcat: {
          std::vector<int> srcs;
          std::vector<memory::desc> mds;
          for (int in : n.inputs) {
            int t = value(in);
            // Concat wants one data type; a custom op's f32 output is converted.
            if (tensors[t].md.data_type() != act)
              t = as(t, memory::desc(tensors[t].md.dims(), act, tag::nchw));
            srcs.push_back(t);
            mds.push_back(tensors[t].md);
          }
          const memory::desc dst_any(dims4(oc, oh, ow), act, tag::any);
          dnnl::concat::primitive_desc pd(dst_any, 1, mds, eng, base_attr);
          note_scratch(pd.scratchpad_desc());
          const int dst = add_tensor(pd.dst_desc());
          Step &s = add_step(dnnl::concat(pd), "concat");
          for (size_t k = 0; k < srcs.size(); ++k)
            use(s, DNNL_ARG_MULTIPLE_SRC + static_cast<int>(k), srcs[k], false);
          use(s, DNNL_ARG_DST, dst, true);
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kResize: {
          const int in = n.inputs[0];
          const int ih = hs[in], iw = ws[in];
          const bool native = n.bilinear ? n.coordinates == ResizeCoordinates::kHalfPixel
                                         : n.coordinates == ResizeCoordinates::kAsymmetric;
          if (native) {
            // oneDNN's linear resampling is half-pixel with edge clamping, and
            // its nearest picks floor(x_out / zoom) for integer zooms: what
            // the graph means by those two.
            const int src = value(in);
            const memory::desc dst_any(dims4(oc, oh, ow), act, tag::any);
            dnnl::resampling_forward::desc d(dnnl::prop_kind::forward_inference,
                                             n.bilinear ? dnnl::algorithm::resampling_linear
                                                        : dnnl::algorithm::resampling_nearest,
                                             tensors[src].md, dst_any);
            dnnl::resampling_forward::primitive_desc pd(d, base_attr, eng);
            note_scratch(pd.scratchpad_desc());
            const int dst = add_tensor(pd.dst_desc());
            Step &s = add_step(dnnl::resampling_forward(pd), "resize");
            use(s, DNNL_ARG_SRC, src, false);
            use(s, DNNL_ARG_DST, dst, true);
            tensor_of_op[oi] = dst;
            break;
          }
          // The other modes: our own loop on plain f32 (nearest as bilinear
          // with both taps on the cell).
          const int src = as(value(in), f32_plain(oc, ih, iw));
          const int dst = add_tensor(f32_plain(oc, oh, ow));
          Step s;
          s.kind = "resize";
          steps.push_back(std::move(s));
          Step &st = steps.back();
          use(st, 0, src, false);
          use(st, 0, dst, true);
          auto y0 = std::make_shared<std::vector<int> >(),
               y1 = std::make_shared<std::vector<int> >(),
               x0 = std::make_shared<std::vector<int> >(),
               x1 = std::make_shared<std::vector<int> >();
          auto wy = std::make_shared<std::vector<float> >(),
               wx = std::make_shared<std::vector<float> >();
          resize_axis(ih, oh, n.coordinates, n.bilinear, y0.get(), y1.get(), wy.get());
          resize_axis(iw, ow, n.coordinates, n.bilinear, x0.get(), x1.get(), wx.get());
          memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
          st.custom = [=]() {
            const float *in_p = static_cast<const float *>(src_mem.get_data_handle());
            float *out_p = static_cast<float *>(dst_mem.get_data_handle());
#pragma omp parallel for schedule(static)
            for (int c = 0; c < oc; ++c) {
              const float *plane = in_p + static_cast<size_t>(c) * ih * iw;
              float *o = out_p + static_cast<size_t>(c) * oh * ow;
              for (int y = 0; y < oh; ++y) {
                const float *r0 = plane + (*y0)[y] * iw, *r1 = plane + (*y1)[y] * iw;
                const float fy = (*wy)[y];
                for (int x = 0; x < ow; ++x) {
                  const float fx = (*wx)[x];
                  const float top = r0[(*x0)[x]] + fx * (r0[(*x1)[x]] - r0[(*x0)[x]]);
                  const float bot = r1[(*x0)[x]] + fx * (r1[(*x1)[x]] - r1[(*x0)[x]]);
                  o[y * ow + x] = top + fy * (bot - top);
                }
              }
            }
          };
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kMaxPool:
        case OpKind::kAvgPool: {
          const int in = n.inputs[0];
          int t, l, b, r;
          resolve_padding(n, hs[in], ws[in], &t, &l, &b, &r);
          const int src = value(in);
          const memory::desc dst_any(dims4(oc, oh, ow), tensors[src].md.data_type(), tag::any);
          dnnl::pooling_forward::desc d(dnnl::prop_kind::forward_inference,
                                        n.op == OpKind::kMaxPool
                                            ? dnnl::algorithm::pooling_max
                                            : dnnl::algorithm::pooling_avg_exclude_padding,
                                        tensors[src].md, dst_any, {n.stride_h, n.stride_w},
                                        {n.kernel_h, n.kernel_w}, {t, l}, {b, r});
          dnnl::pooling_forward::primitive_desc pd(d, base_attr, eng);
          note_scratch(pd.scratchpad_desc());
          const int dst = add_tensor(pd.dst_desc());
          Step &s = add_step(dnnl::pooling_forward(pd), "pool");
          use(s, DNNL_ARG_SRC, src, false);
          use(s, DNNL_ARG_DST, dst, true);
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kGlobalAvgPool: {
          // An average pool whose window is the whole input.
          const int in = n.inputs[0];
          const int src = value(in);
          const memory::desc dst_any(dims4(oc, 1, 1), tensors[src].md.data_type(), tag::any);
          dnnl::pooling_forward::desc d(
              dnnl::prop_kind::forward_inference, dnnl::algorithm::pooling_avg_exclude_padding,
              tensors[src].md, dst_any, {1, 1}, {hs[in], ws[in]}, {0, 0}, {0, 0});
          dnnl::pooling_forward::primitive_desc pd(d, base_attr, eng);
          note_scratch(pd.scratchpad_desc());
          const int dst = add_tensor(pd.dst_desc());
          Step &s = add_step(dnnl::pooling_forward(pd), "global pool");
          use(s, DNNL_ARG_SRC, src, false);
          use(s, DNNL_ARG_DST, dst, true);
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kPad: {
          // Our own loop on plain f32: zeros, then each input plane in its
          // place (facemesh pads channels only: 3 times, at most 48 x 48 x 128).
          const int in = n.inputs[0];
          const int ic = g.nodes[in].channels, ih = hs[in], iw = ws[in];
          const int src = as(value(in), f32_plain(ic, ih, iw));
          const int dst = add_tensor(f32_plain(oc, oh, ow));
          Step st;
          st.kind = "pad";
          steps.push_back(std::move(st));
          Step &s = steps.back();
          use(s, 0, src, false);
          use(s, 0, dst, true);
          const int c0 = n.pad_channels_begin, top = n.pad_top, left = n.pad_left;
          memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
          s.custom = [=]() {
            const float *x = static_cast<const float *>(src_mem.get_data_handle());
            float *y = static_cast<float *>(dst_mem.get_data_handle());
            std::memset(y, 0, sizeof(float) * static_cast<size_t>(oc) * oh * ow);
#pragma omp parallel for schedule(static)
            for (int c = 0; c < ic; ++c)
              for (int r = 0; r < ih; ++r)
                std::memcpy(y + (static_cast<size_t>(c + c0) * oh + r + top) * ow + left,
                            x + (static_cast<size_t>(c) * ih + r) * iw, sizeof(float) * iw);
          };
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kMeanVarianceNorm: {
          // Our own loop: oneDNN 2.6's batch normalisation (statistics of the
          // frame) was measured 10x less accurate than OpenCV DNN against a
          // double-precision reference on the default model (2.5e-4 vs 2e-5
          // of the output range), which the per-frame normalisation of every
          // backbone layer amplifies. Sums of x and x^2 in double, then one
          // scale/shift/clamp pass, in the producer's layout when it is NHWC
          // (what oneDNN's AVX-512 f32 convolutions pick here) or NCHW.
          const int in = n.inputs[0];
          const memory::desc nhwc(dims4(oc, oh, ow), dt::f32, tag::nhwc);
          const memory::desc nchw = f32_plain(oc, oh, ow);
          const memory::desc &have = tensors[value(in)].md;
          const bool channels_last = !(have == nchw);
          const int src = as(value(in), channels_last ? nhwc : nchw);
          const int dst = add_tensor(channels_last ? nhwc : nchw);
          Step st;
          st.kind = "mean-variance norm";
          steps.push_back(std::move(st));
          Step &s = steps.back();
          use(s, 0, src, false);
          use(s, 0, dst, true);
          auto scale = std::make_shared<std::vector<float> >(oc),
               shift = std::make_shared<std::vector<float> >(oc);
          for (int c = 0; c < oc; ++c) {
            (*scale)[c] = n.scale.empty() ? 1.f : n.scale[n.scale.size() == 1 ? 0 : c];
            (*shift)[c] = n.shift.empty() ? 0.f : n.shift[n.shift.size() == 1 ? 0 : c];
          }
          std::vector<Activation> acts;
          for (const PostOp &p : op.post) acts.push_back(p.act);
          // ReLU/clip chains (all the models have) as one clamp in the loop.
          bool clamps_only = true;
          float lo = -std::numeric_limits<float>::infinity(), hi = -lo;
          for (const Activation &a : acts) {
            if (a.kind == ActivationKind::kRelu) {
              lo = std::max(lo, 0.f);
              hi = std::max(hi, 0.f);
            } else if (a.kind == ActivationKind::kClip) {
              lo = std::min(std::max(lo, a.lo), a.hi);
              hi = std::min(std::max(hi, a.lo), a.hi);
            } else if (a.kind != ActivationKind::kNone) {
              clamps_only = false;
            }
          }
          const float eps = n.epsilon;
          const size_t hw = static_cast<size_t>(oh) * ow;
          const int nt = options.threads > 0 ? options.threads : omp_get_max_threads();
          // Per-thread partial sums and the per-channel factors: allocated here, once.
          auto sums = std::make_shared<std::vector<double> >(static_cast<size_t>(nt) * 2 * oc);
          auto ab = std::make_shared<std::vector<float> >(2 * static_cast<size_t>(oc));
          memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
          s.custom = [=]() {
            const float *x = static_cast<const float *>(src_mem.get_data_handle());
            float *y = static_cast<float *>(dst_mem.get_data_handle());
            double *part = sums->data();
            float *a = ab->data(), *b = a + oc;
            // Sums of x and x^2 in double (no cancellation at these ranges).
#pragma omp parallel num_threads(nt)
            {
              const int t = omp_get_thread_num(), k = omp_get_num_threads();
              double *sx = part + static_cast<size_t>(t) * 2 * oc, *sq = sx + oc;
              std::fill(sx, sx + 2 * oc, 0.0);
              if (channels_last) {
                const size_t p0 = hw * t / k, p1 = hw * (t + 1) / k;
                for (size_t i = p0; i < p1; ++i) {
                  const float *row = x + i * oc;
#pragma omp simd
                  for (int c = 0; c < oc; ++c) {
                    const double v = row[c];
                    sx[c] += v;
                    sq[c] += v * v;
                  }
                }
              } else {
                for (int c = t; c < oc; c += k) {
                  const float *plane = x + c * hw;
                  double s1 = 0, s2 = 0;
#pragma omp simd reduction(+ : s1, s2)
                  for (size_t i = 0; i < hw; ++i) {
                    const double v = plane[i];
                    s1 += v;
                    s2 += v * v;
                  }
                  sx[c] = s1;
                  sq[c] = s2;
                }
              }
#pragma omp barrier
#pragma omp for schedule(static)
              for (int c = 0; c < oc; ++c) {
                double s1 = 0, s2 = 0;
                for (int j = 0; j < k; ++j) {
                  s1 += part[static_cast<size_t>(j) * 2 * oc + c];
                  s2 += part[static_cast<size_t>(j) * 2 * oc + oc + c];
                }
                const double mean = s1 / hw;
                const double var = std::max(s2 / hw - mean * mean, 0.0);
                const double inv = 1.0 / std::sqrt(var + eps);
                a[c] = static_cast<float>(inv * (*scale)[c]);
                b[c] = static_cast<float>((*shift)[c] - mean * inv * (*scale)[c]);
              }
              // (the implicit barrier of omp for)
              if (channels_last) {
                const size_t p0 = hw * t / k, p1 = hw * (t + 1) / k;
                for (size_t i = p0; i < p1; ++i) {
                  const float *row = x + i * oc;
                  float *out = y + i * oc;
                  if (clamps_only) {
#pragma omp simd
                    for (int c = 0; c < oc; ++c)
                      out[c] = std::min(std::max(row[c] * a[c] + b[c], lo), hi);
                  } else {
                    for (int c = 0; c < oc; ++c) {
                      float v = row[c] * a[c] + b[c];
                      for (const Activation &act : acts) v = apply_activation(act, v, c);
                      out[c] = v;
                    }
                  }
                }
              } else {
                for (int c = t; c < oc; c += k) {
                  const float *plane = x + c * hw;
                  float *out = y + c * hw;
                  const float ac = a[c], bc = b[c];
                  for (size_t i = 0; i < hw; ++i) {
                    float v = plane[i] * ac + bc;
                    if (clamps_only)
                      v = std::min(std::max(v, lo), hi);
                    else
                      for (const Activation &act : acts) v = apply_activation(act, v, c);
                    out[i] = v;
                  }
                }
              }
            }
          };
          tensor_of_op[oi] = dst;
          break;
        }
        case OpKind::kActivation: {
          tensor_of_op[oi] = activation_step(value(n.inputs[0]), n.activation, oc);
          break;
        }
      }
      if (tensor_of_op[oi] < 0) return fail(error, node_label(g, id) + ": not built");
    }
    // The output, as the caller's contiguous NCHW float.
    const int out = value(g.output);
    current = g.output;
    out_c = g.nodes[g.output].channels;
    out_h = hs[g.output];
    out_w = ws[g.output];
    output_tensor = add_tensor(f32_plain(out_c, out_h, out_w), true);
    add_reorder(out, output_tensor, "output reorder");
  } catch (const std::exception &e) {
    return fail(error, "oneDNN cannot build " + node_label(g, current) + ": " + e.what());
  }
  plan_memory();
  return true;
}

OneDnnEngine::OneDnnEngine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OneDnnEngine::~OneDnnEngine() = default;

std::unique_ptr<OneDnnEngine> OneDnnEngine::create(const Graph &graph, int in_width, int in_height,
                                                   const Options &options, std::string *error) {
  std::string local;
  if (!error) error = &local;
  Graph g = graph;
  if (!validate_graph(g, error)) return nullptr;
  if (in_width <= 0 || in_height <= 0) {
    *error = "input size " + std::to_string(in_width) + "x" + std::to_string(in_height) +
             " is not positive";
    return nullptr;
  }
  Options opt = options;
  if (opt.precision == Precision::kAuto) opt.precision = auto_precision(g);
  if (!onednn_supports(opt.precision, error)) return nullptr;
  if (opt.precision == Precision::kInt8 && !has_activation_ranges(g)) {
    *error =
        "precision=int8 needs a quantized model (activation ranges on its convolutions, "
        "as an INT8 OpenVINO IR has); " +
        g.source + " has none: use fp32 or bf16";
    return nullptr;
  }
  if (g.emulate_quantization && opt.precision != Precision::kInt8) {
    // What OpenCV DNN computes for such a graph (clamps and rounding at every
    // range) would differ from a plain float forward: refuse rather than
    // silently compute something else.
    *error = "the graph asks for its quantisation to be emulated (" + g.source +
             "), which the oneDNN engine does in precision=int8 only (or use the float variant "
             "of the model)";
    return nullptr;
  }
  if (opt.threads < 0) {
    *error = "threads must be >= 0";
    return nullptr;
  }
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  auto impl = std::make_unique<Impl>();
  impl->options = opt;
  impl->act = opt.precision == Precision::kBf16 ? dt::bf16 : dt::f32;
  impl->int8 = opt.precision == Precision::kInt8;
  try {
    if (!impl->build(g, in_width, in_height, error)) return nullptr;
  } catch (const dnnl::error &e) {
    *error = std::string("oneDNN: ") + e.what();
    return nullptr;
  }
  return std::unique_ptr<OneDnnEngine>(new OneDnnEngine(std::move(impl)));
}

bool OneDnnEngine::forward(const float *input, float *output, std::string *error) {
  return impl_->run(input, output, nullptr, error);
}

bool OneDnnEngine::forward_profiled(const float *input, float *output,
                                    std::vector<StepProfile> *profile, std::string *error) {
  return impl_->run(input, output, profile, error);
}

int OneDnnEngine::input_channels() const { return impl_->in_c; }
int OneDnnEngine::output_channels() const { return impl_->out_c; }
int OneDnnEngine::output_height() const { return impl_->out_h; }
int OneDnnEngine::output_width() const { return impl_->out_w; }
Precision OneDnnEngine::precision() const { return impl_->options.precision; }

std::string OneDnnEngine::describe() const {
  const dnnl_version_t *v = dnnl_version();
  std::string s = "oneDNN " + std::to_string(v->major) + "." + std::to_string(v->minor) + "." +
                  std::to_string(v->patch) + " " + precision_name(impl_->options.precision) + ", ";
  s += impl_->options.threads > 0 ? std::to_string(impl_->options.threads) + " threads"
                                  : std::to_string(omp_get_max_threads()) + " threads (default)";
  s += ", " + std::to_string(impl_->steps.size()) + " steps, " + isa_name();
  // libgomp reads its wait policy once, when it is loaded: too late for us to
  // set. Its default spins at every barrier, and with 2 threads on 2 cores
  // shared with a decoder and an encoder (or other processes) the spinning
  // thread takes the core its partner needs (docs/PERFORMANCE.md: 351-559 ms
  // CPU per forward instead of 61 on a loaded machine). Say so where it matters.
  const int threads = impl_->options.threads > 0 ? impl_->options.threads : omp_get_max_threads();
  const char *policy = std::getenv("OMP_WAIT_POLICY");
  if (threads > 1 && (!policy || std::string(policy) != "passive"))
    s += " (OpenMP spins while waiting: OMP_WAIT_POLICY=passive in the environment is much "
         "faster when other threads compete for the cores)";
  return s;
}

#endif  // POSE_HAVE_ONEDNN

}  // namespace pose::net
