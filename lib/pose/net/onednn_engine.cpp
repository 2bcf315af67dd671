#include "pose/net/onednn_engine.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <stdexcept>

#ifdef POSE_HAVE_ONEDNN
#include <omp.h>

#include <dnnl.hpp>
#include <dnnl_debug.h>

#include "pose/net/onednn_fusion.h"
#include "pose/net/onednn_impl.h"
#include "pose/net/onednn_kernels.h"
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

namespace onednn {

std::string md_string(const dnnl::memory::desc &md) {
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

dnnl::primitive_attr fresh_attr() {
  dnnl::primitive_attr a;
  a.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  return a;
}

}  // namespace onednn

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

// CPU time of the whole process: a step's cost on all its threads, and
// independent of other processes competing for the cores.
double process_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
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

// --- Tensors and steps -------------------------------------------------------

int OneDnnEngine::Impl::add_tensor(const memory::desc &md, bool external) {
  Tensor t;
  t.md = md;
  t.external = external;
  t.mem = memory(md, eng, DNNL_MEMORY_NONE);
  tensors.push_back(std::move(t));
  return static_cast<int>(tensors.size()) - 1;
}

void OneDnnEngine::Impl::note_scratch(const memory::desc &md) {
  scratch_bytes = std::max(scratch_bytes, md.get_size());
}

OneDnnEngine::Impl::Step &OneDnnEngine::Impl::add_step(dnnl::primitive prim,
                                                       const std::string &kind) {
  Step s;
  s.prim = std::move(prim);
  s.has_prim = true;
  s.kind = kind;
  steps.push_back(std::move(s));
  return steps.back();
}

OneDnnEngine::Impl::Step &OneDnnEngine::Impl::add_custom_step(const std::string &kind) {
  Step s;
  s.kind = kind;
  steps.push_back(std::move(s));
  return steps.back();
}

void OneDnnEngine::Impl::use(Step &s, int arg, int tensor, bool writes) {
  s.tensor_args.emplace_back(arg, tensor);
  const int idx = static_cast<int>(steps.size()) - 1;
  Tensor &t = tensors[tensor];
  if (writes && t.first < 0) t.first = idx;
  t.last = std::max(t.last, idx);
  if (!writes && t.first < 0) t.first = idx;
}

void OneDnnEngine::Impl::add_reorder(int src, int dst, const std::string &kind) {
  dnnl::reorder::primitive_desc pd;
  try {
    pd = dnnl::reorder::primitive_desc(eng, tensors[src].md, eng, tensors[dst].md, base_attr);
  } catch (const dnnl::error &e) {
    throw std::runtime_error("no reorder from " + onednn::md_string(tensors[src].md) + " to " +
                             onednn::md_string(tensors[dst].md));
  }
  note_scratch(pd.scratchpad_desc());
  Step &s = add_step(dnnl::reorder(pd), kind);
  use(s, DNNL_ARG_FROM, src, false);
  use(s, DNNL_ARG_TO, dst, true);
}

int OneDnnEngine::Impl::as(int t, const memory::desc &want) {
  if (tensors[t].md == want) return t;
  for (auto &[from, md, to] : converted)
    if (from == t && md == want) return to;
  const int c = add_tensor(want);
  add_reorder(t, c);
  converted.emplace_back(t, want, c);
  return c;
}

dnnl::memory OneDnnEngine::Impl::const_memory(const memory::desc &md, const void *data) {
  memory m(md, eng);
  std::memcpy(m.get_data_handle(), data, md.get_size());
  return m;
}

int OneDnnEngine::Impl::quantized(int t, const QuantRange &range, int c, int h, int w, bool to_u8) {
  for (const Quantized &q : quantized_cache)
    if (q.from == t && q.to_u8 == to_u8 && same_range(q.range, range)) return q.to;
  const memory::dims dims{1, c, h, w};
  const int src = as(t, memory::desc(dims, dt::f32, tag::nhwc));
  const int dst = add_tensor(memory::desc(dims, to_u8 ? dt::u8 : dt::f32, tag::nhwc));
  Step &s = add_custom_step(to_u8 ? "quantize u8" : "quantize f32");
  use(s, 0, src, false);
  use(s, 0, dst, true);
  auto kernel = std::make_shared<onednn::QuantizeKernel>(range, c, h, w, to_u8);
  memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
  s.custom = [kernel, src_mem, dst_mem]() {
    kernel->run(static_cast<const float *>(src_mem.get_data_handle()), dst_mem.get_data_handle());
  };
  quantized_cache.push_back({t, range, to_u8, dst});
  return dst;
}

void OneDnnEngine::Impl::plan_memory() {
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

bool OneDnnEngine::Impl::run(const float *input, float *output, std::vector<StepProfile> *profile,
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

// --- Compiling ---------------------------------------------------------------

bool OneDnnEngine::Impl::build(const Graph &g, int in_w, int in_h, std::string *error) {
  std::vector<int> hs, ws;
  if (!infer_sizes(g, in_h, in_w, &hs, &ws, error)) return false;
  const onednn::FusionPlan plan = onednn::plan_fusion(g, hs, ws, int8);
  onednn::BuildContext ctx{g, in_w, in_h, hs, ws, plan, std::vector<int>(plan.ops.size(), -1)};
  int current = g.output;
  try {
    for (size_t oi = 0; oi < plan.ops.size(); ++oi) {
      current = plan.ops[oi].node;
      ctx.tensor_of_op[oi] = build_op(ctx, static_cast<int>(oi));
      if (ctx.tensor_of_op[oi] < 0) return fail(error, node_label(g, current) + ": not built");
    }
    // The output, as the caller's contiguous NCHW float.
    const int out = ctx.value(g.output);
    current = g.output;
    out_c = g.nodes[g.output].channels;
    out_h = hs[g.output];
    out_w = ws[g.output];
    output_tensor = add_tensor(memory::desc({1, out_c, out_h, out_w}, dt::f32, tag::nchw), true);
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
  // thread takes the core its partner needs, several times the CPU per forward
  // on a loaded machine (docs/PERFORMANCE.md, "1 and 2 threads, and OpenMP's
  // wait policy"). Say so where it matters.
  const int threads = impl_->options.threads > 0 ? impl_->options.threads : omp_get_max_threads();
  const char *policy = std::getenv("OMP_WAIT_POLICY");
  if (threads > 1 && (!policy || std::string(policy) != "passive"))
    s += " (OpenMP spins while waiting: OMP_WAIT_POLICY=passive in the environment is much "
         "faster when other threads compete for the cores)";
  return s;
}

#endif  // POSE_HAVE_ONEDNN

}  // namespace pose::net
