// OpenCL backend of the post-processing (see opencl_postprocess.h). Two
// kernels (kernels/peaks.cl, kernels/limbs.cl, embedded at build time by
// embed_cl.py) do the data-parallel steps; everything sequential (the plateau
// rule, peak caps, candidate order, the chain itself, association, frame
// transform) is the CPU code, called through parse_steps.h, so the two
// backends can only differ inside the kernels.
#include "pose/parse/opencl_postprocess.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <utility>

#include "pose/parse/parse_steps.h"

#ifdef POSE_HAVE_OPENCL
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include "opencl_kernels.h"
#endif

namespace pose {

#ifndef POSE_HAVE_OPENCL

// ---- Built without OpenCL: the same API, always unavailable ----------------

namespace {
constexpr const char kNotBuilt[] =
    "gst-pose was built without OpenCL (no OpenCL headers/loader found at configure time, or "
    "-Dopencl=disabled); install ocl-icd-opencl-dev, opencl-headers and an ICD such as "
    "pocl-opencl-icd, then reconfigure";
}

bool opencl_available(std::string *why) {
  if (why) *why = kNotBuilt;
  return false;
}

bool opencl_device_is_gpu() { return false; }

struct OpenClPostprocessor::Impl {
  std::string name;
  std::string error;
};

OpenClPostprocessor::OpenClPostprocessor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenClPostprocessor::~OpenClPostprocessor() = default;

std::unique_ptr<OpenClPostprocessor> OpenClPostprocessor::create(std::string *error) {
  if (error) *error = kNotBuilt;
  return nullptr;
}

ParseResult OpenClPostprocessor::parse(const ModelDef &model, const TensorView &tensor,
                                       const CellTransform &transform, const ParseParams &params,
                                       float stride) {
  return pose::parse(model, tensor, transform, params, stride);
}

bool OpenClPostprocessor::find_peaks(const ModelDef &, const TensorView &, const ParseParams &,
                                     std::vector<std::vector<Peak>> *, std::string *error) {
  if (error) *error = kNotBuilt;
  return false;
}

bool OpenClPostprocessor::score_candidates(const ModelDef &, const TensorView &,
                                           const std::vector<std::vector<Peak>> &,
                                           const ParseParams &, float, std::vector<Connection> *,
                                           std::string *error) {
  if (error) *error = kNotBuilt;
  return false;
}

const std::string &OpenClPostprocessor::device_name() const { return impl_->name; }
bool OpenClPostprocessor::device_is_gpu() const { return false; }
double OpenClPostprocessor::build_ms() const { return 0.0; }
std::string OpenClPostprocessor::device_error() const { return impl_->error; }

#else  // POSE_HAVE_OPENCL

namespace {

// ---- Small RAII owners for OpenCL handles ----------------------------------

template <typename T, cl_int (*Release)(T)>
class ClHandle {
 public:
  ClHandle() = default;
  explicit ClHandle(T h) : h_(h) {}
  ~ClHandle() { reset(); }
  ClHandle(const ClHandle &) = delete;
  ClHandle &operator=(const ClHandle &) = delete;
  ClHandle(ClHandle &&o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  ClHandle &operator=(ClHandle &&o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  void reset(T h = nullptr) {
    if (h_) Release(h_);
    h_ = h;
  }
  T get() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

using ClContext = ClHandle<cl_context, clReleaseContext>;
using ClQueue = ClHandle<cl_command_queue, clReleaseCommandQueue>;
using ClProgram = ClHandle<cl_program, clReleaseProgram>;
using ClKernel = ClHandle<cl_kernel, clReleaseKernel>;
using ClMem = ClHandle<cl_mem, clReleaseMemObject>;

const char *cl_error_name(cl_int e) {
  switch (e) {
    case CL_SUCCESS:
      return "CL_SUCCESS";
    case CL_DEVICE_NOT_FOUND:
      return "CL_DEVICE_NOT_FOUND";
    case CL_DEVICE_NOT_AVAILABLE:
      return "CL_DEVICE_NOT_AVAILABLE";
    case CL_COMPILER_NOT_AVAILABLE:
      return "CL_COMPILER_NOT_AVAILABLE";
    case CL_MEM_OBJECT_ALLOCATION_FAILURE:
      return "CL_MEM_OBJECT_ALLOCATION_FAILURE";
    case CL_OUT_OF_RESOURCES:
      return "CL_OUT_OF_RESOURCES";
    case CL_OUT_OF_HOST_MEMORY:
      return "CL_OUT_OF_HOST_MEMORY";
    case CL_BUILD_PROGRAM_FAILURE:
      return "CL_BUILD_PROGRAM_FAILURE";
    case CL_INVALID_VALUE:
      return "CL_INVALID_VALUE";
    case CL_INVALID_PLATFORM:
      return "CL_INVALID_PLATFORM";
    case CL_INVALID_DEVICE:
      return "CL_INVALID_DEVICE";
    case CL_INVALID_CONTEXT:
      return "CL_INVALID_CONTEXT";
    case CL_INVALID_COMMAND_QUEUE:
      return "CL_INVALID_COMMAND_QUEUE";
    case CL_INVALID_MEM_OBJECT:
      return "CL_INVALID_MEM_OBJECT";
    case CL_INVALID_PROGRAM:
      return "CL_INVALID_PROGRAM";
    case CL_INVALID_KERNEL_NAME:
      return "CL_INVALID_KERNEL_NAME";
    case CL_INVALID_KERNEL_ARGS:
      return "CL_INVALID_KERNEL_ARGS";
    case CL_INVALID_ARG_INDEX:
      return "CL_INVALID_ARG_INDEX";
    case CL_INVALID_ARG_VALUE:
      return "CL_INVALID_ARG_VALUE";
    case CL_INVALID_ARG_SIZE:
      return "CL_INVALID_ARG_SIZE";
    case CL_INVALID_WORK_DIMENSION:
      return "CL_INVALID_WORK_DIMENSION";
    case CL_INVALID_WORK_GROUP_SIZE:
      return "CL_INVALID_WORK_GROUP_SIZE";
    case CL_INVALID_GLOBAL_WORK_SIZE:
      return "CL_INVALID_GLOBAL_WORK_SIZE";
    case CL_INVALID_BUFFER_SIZE:
      return "CL_INVALID_BUFFER_SIZE";
    case -1001:
      return "CL_PLATFORM_NOT_FOUND_KHR (no OpenCL ICD installed)";
    default:
      return "unknown OpenCL error";
  }
}

// Every OpenCL failure inside one frame becomes this, caught in parse().
struct ClFailure {
  std::string what;
};

void check(cl_int err, const char *call) {
  if (err != CL_SUCCESS) {
    throw ClFailure{std::string(call) + " failed: " + cl_error_name(err) + " (" +
                    std::to_string(err) + ")"};
  }
}

std::string platform_string(cl_platform_id p, cl_platform_info what) {
  size_t size = 0;
  if (clGetPlatformInfo(p, what, 0, nullptr, &size) != CL_SUCCESS || size == 0) return {};
  std::string s(size, '\0');
  clGetPlatformInfo(p, what, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::string device_string(cl_device_id d, cl_device_info what) {
  size_t size = 0;
  if (clGetDeviceInfo(d, what, 0, nullptr, &size) != CL_SUCCESS || size == 0) return {};
  std::string s(size, '\0');
  clGetDeviceInfo(d, what, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct DeviceChoice {
  cl_platform_id platform = nullptr;
  cl_device_id device = nullptr;
  std::string name;
  bool is_gpu = false;
};

// See the header for the order. Returns false with *why when nothing fits.
bool choose_device(DeviceChoice *out, std::string *why) {
  cl_uint num_platforms = 0;
  cl_int err = clGetPlatformIDs(0, nullptr, &num_platforms);
  if (err != CL_SUCCESS || num_platforms == 0) {
    if (why) {
      *why = std::string("no OpenCL platform found (") +
             (err == CL_SUCCESS ? "no ICD registered in /etc/OpenCL/vendors" : cl_error_name(err)) +
             "); install an OpenCL driver, e.g. pocl-opencl-icd for the CPU";
    }
    return false;
  }
  std::vector<cl_platform_id> platforms(num_platforms);
  clGetPlatformIDs(num_platforms, platforms.data(), nullptr);

  const char *wanted_env = std::getenv("GST_POSE_OPENCL_DEVICE");
  const std::string wanted = wanted_env ? lower(wanted_env) : std::string();
  std::vector<DeviceChoice> all;
  for (cl_platform_id p : platforms) {
    cl_uint n = 0;
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &n) != CL_SUCCESS || n == 0) continue;
    std::vector<cl_device_id> devices(n);
    clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, n, devices.data(), nullptr);
    for (cl_device_id d : devices) {
      cl_bool available = CL_FALSE, compiler = CL_FALSE;
      clGetDeviceInfo(d, CL_DEVICE_AVAILABLE, sizeof(available), &available, nullptr);
      clGetDeviceInfo(d, CL_DEVICE_COMPILER_AVAILABLE, sizeof(compiler), &compiler, nullptr);
      if (!available || !compiler) continue;
      cl_device_type type = 0;
      clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof(type), &type, nullptr);
      all.push_back({p, d,
                     platform_string(p, CL_PLATFORM_NAME) + ": " + device_string(d, CL_DEVICE_NAME),
                     (type & CL_DEVICE_TYPE_GPU) != 0});
    }
  }
  if (all.empty()) {
    if (why) *why = "OpenCL platforms exist but none has an available device with a compiler";
    return false;
  }
  if (!wanted.empty()) {
    for (const DeviceChoice &c : all) {
      if (lower(c.name).find(wanted) != std::string::npos) {
        *out = c;
        return true;
      }
    }
    if (why) {
      *why = "no OpenCL device matches GST_POSE_OPENCL_DEVICE='" + std::string(wanted_env) +
             "'; available:";
      for (const DeviceChoice &c : all) *why += " [" + c.name + "]";
    }
    return false;
  }
  for (const DeviceChoice &c : all) {
    if (c.is_gpu) {
      *out = c;
      return true;
    }
  }
  *out = all.front();
  return true;
}

// A device buffer that only grows (frames of one stream have one size, so
// after the first frame nothing is allocated).
struct DeviceBuffer {
  ClMem mem;
  size_t capacity = 0;
  void ensure(cl_context ctx, size_t bytes, cl_mem_flags flags) {
    if (bytes == 0) bytes = 16;
    if (mem && capacity >= bytes) return;
    const size_t grown = std::max(bytes, capacity + capacity / 2);
    cl_int err = CL_SUCCESS;
    cl_mem m = clCreateBuffer(ctx, flags, grown, nullptr, &err);
    check(err, "clCreateBuffer");
    mem.reset(m);
    capacity = grown;
  }
};

// The element span of a strided view, so it can be uploaded as one block.
struct Span {
  std::ptrdiff_t min_offset = 0, max_offset = 0;
  size_t elements() const { return static_cast<size_t>(max_offset - min_offset + 1); }
};

Span tensor_span(const TensorView &t) {
  Span s;
  auto add = [&s](int n, std::ptrdiff_t stride) {
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(n - 1) * stride;
    if (last < 0)
      s.min_offset += last;
    else
      s.max_offset += last;
  };
  add(t.channels, t.channel_stride);
  add(t.height, t.row_stride);
  add(t.width, t.col_stride);
  return s;
}

constexpr int kLimbFields = 7;  // see kernels/limbs.cl
// Work-group sizes (see run_peaks); reduced where a device allows less.
constexpr size_t kWorkGroup = 64;
// Peak slots per part read back with the counts (a 54x46 COCO frame of a few
// people has under 10 peaks per part).
constexpr int kPeekSlots = 64;

size_t round_up(size_t n, size_t m) { return (n + m - 1) / m * m; }

}  // namespace

bool opencl_available(std::string *why) {
  DeviceChoice choice;
  return choose_device(&choice, why);
}

bool opencl_device_is_gpu() {
  DeviceChoice choice;
  return choose_device(&choice, nullptr) && choice.is_gpu;
}

struct OpenClPostprocessor::Impl {
  DeviceChoice device;
  ClContext context;
  ClQueue queue;
  ClProgram program;
  ClKernel peaks_kernel;
  ClKernel limbs_kernel;
  double build_ms = 0.0;
  size_t peaks_local[2] = {16, 4};
  size_t limbs_local = 64;

  std::mutex mutex;
  std::string device_error;

  // Reused across frames.
  DeviceBuffer tensor, counts, cells, found, peak_buf, limbs, scores, valid;
  const float *uploaded_data = nullptr;  // what `tensor` holds now (per frame)
  cl_long uploaded_base = 0;
  std::vector<cl_int> host_counts, host_cells, host_limbs;
  std::vector<cl_float> host_found, host_peaks, host_scores;
  std::vector<cl_uchar> host_valid;

  void upload_tensor(const TensorView &t);
  // After a failure: wait for whatever is queued, so no command reads the
  // caller's memory after we return. Errors are ignored (we already failed).
  void drain() {
    if (queue) clFinish(queue.get());
  }
  void set_tensor_args(cl_kernel k, cl_uint first, const TensorView &t);
  void run_peaks(const ModelDef &model, const TensorView &t, const ParseParams &params,
                 std::vector<std::vector<Peak>> *out);
  void run_limbs(const ModelDef &model, const TensorView &t,
                 const std::vector<std::vector<Peak>> &peaks, const ParseParams &params,
                 float stride, std::vector<Connection> *out);
};

void OpenClPostprocessor::Impl::upload_tensor(const TensorView &t) {
  const Span span = tensor_span(t);
  const size_t bytes = span.elements() * sizeof(float);
  tensor.ensure(context.get(), bytes, CL_MEM_READ_ONLY);
  // Not blocking: every path ends in a blocking read or clFinish (drain() on
  // errors) before the caller's buffer can go away, and each blocking call is
  // a round trip that costs more than the copy itself on PoCL.
  check(clEnqueueWriteBuffer(queue.get(), tensor.mem.get(), CL_FALSE, 0, bytes,
                             t.data + span.min_offset, 0, nullptr, nullptr),
        "clEnqueueWriteBuffer(tensor)");
  uploaded_data = t.data;
  uploaded_base = -span.min_offset;
}

void OpenClPostprocessor::Impl::set_tensor_args(cl_kernel k, cl_uint first, const TensorView &t) {
  cl_mem m = tensor.mem.get();
  const cl_long cs = t.channel_stride, rs = t.row_stride, xs = t.col_stride;
  check(clSetKernelArg(k, first + 0, sizeof(cl_mem), &m), "clSetKernelArg(tensor)");
  check(clSetKernelArg(k, first + 1, sizeof(cl_long), &uploaded_base), "clSetKernelArg(base)");
  check(clSetKernelArg(k, first + 2, sizeof(cl_long), &cs), "clSetKernelArg(cs)");
  check(clSetKernelArg(k, first + 3, sizeof(cl_long), &rs), "clSetKernelArg(rs)");
  check(clSetKernelArg(k, first + 4, sizeof(cl_long), &xs), "clSetKernelArg(xs)");
}

void OpenClPostprocessor::Impl::run_peaks(const ModelDef &model, const TensorView &t,
                                          const ParseParams &params,
                                          std::vector<std::vector<Peak>> *out) {
  const int parts = model.num_parts();
  out->assign(parts, {});
  if (parts == 0) {
    check(clFinish(queue.get()), "clFinish");  // the upload reads the caller's memory
    return;
  }
  const int capacity = t.height * t.width;
  cl_context ctx = context.get();
  counts.ensure(ctx, parts * sizeof(cl_int), CL_MEM_READ_WRITE);
  cells.ensure(ctx, static_cast<size_t>(parts) * capacity * sizeof(cl_int), CL_MEM_WRITE_ONLY);
  found.ensure(ctx, static_cast<size_t>(parts) * capacity * 4 * sizeof(cl_float),
               CL_MEM_WRITE_ONLY);
  const cl_int zero = 0;
  check(clEnqueueFillBuffer(queue.get(), counts.mem.get(), &zero, sizeof(zero), 0,
                            parts * sizeof(cl_int), 0, nullptr, nullptr),
        "clEnqueueFillBuffer(counts)");

  cl_kernel k = peaks_kernel.get();
  set_tensor_args(k, 0, t);
  const cl_int heat_offset = model.layout.heatmap_offset, h = t.height, w = t.width;
  const cl_float threshold = params.peak_threshold;
  const cl_int radius = params.refine_radius, cap = capacity;
  cl_mem m_counts = counts.mem.get(), m_cells = cells.mem.get(), m_found = found.mem.get();
  check(clSetKernelArg(k, 5, sizeof(cl_int), &heat_offset), "clSetKernelArg");
  check(clSetKernelArg(k, 6, sizeof(cl_int), &h), "clSetKernelArg");
  check(clSetKernelArg(k, 7, sizeof(cl_int), &w), "clSetKernelArg");
  check(clSetKernelArg(k, 8, sizeof(cl_float), &threshold), "clSetKernelArg");
  check(clSetKernelArg(k, 9, sizeof(cl_int), &radius), "clSetKernelArg");
  check(clSetKernelArg(k, 10, sizeof(cl_int), &cap), "clSetKernelArg");
  check(clSetKernelArg(k, 11, sizeof(cl_mem), &m_counts), "clSetKernelArg");
  check(clSetKernelArg(k, 12, sizeof(cl_mem), &m_cells), "clSetKernelArg");
  check(clSetKernelArg(k, 13, sizeof(cl_mem), &m_found), "clSetKernelArg");
  // A fixed work-group shape: PoCL compiles a kernel once per local size, and
  // letting it choose from the global size would recompile for every new
  // frame size (seconds). The kernel ignores the padding items.
  const size_t local[3] = {peaks_local[0], peaks_local[1], 1};
  const size_t global[3] = {round_up(w, local[0]), round_up(h, local[1]),
                            static_cast<size_t>(parts)};
  check(clEnqueueNDRangeKernel(queue.get(), k, 3, nullptr, global, local, 0, nullptr, nullptr),
        "clEnqueueNDRangeKernel(find_peaks)");

  // Counts and the first kPeekSlots slots of every part come back together
  // (one round trip); only a part with more peaks than that costs a second.
  // One rectangular read per buffer covers all parts.
  auto read_slots = [&](int row) {
    host_cells.resize(static_cast<size_t>(parts) * row);
    host_found.resize(static_cast<size_t>(parts) * row * 4);
    auto read_rect = [&](cl_mem m, size_t elem, void *dst) {
      const size_t origin[3] = {0, 0, 0};
      const size_t region[3] = {row * elem, static_cast<size_t>(parts), 1};
      check(clEnqueueReadBufferRect(queue.get(), m, CL_FALSE, origin, origin, region,
                                    capacity * elem, 0, row * elem, 0, dst, 0, nullptr, nullptr),
            "clEnqueueReadBufferRect(peaks)");
    };
    read_rect(m_cells, sizeof(cl_int), host_cells.data());
    read_rect(m_found, 4 * sizeof(cl_float), host_found.data());
  };
  host_counts.resize(parts);
  check(clEnqueueReadBuffer(queue.get(), m_counts, CL_FALSE, 0, parts * sizeof(cl_int),
                            host_counts.data(), 0, nullptr, nullptr),
        "clEnqueueReadBuffer(counts)");
  int most = std::min(capacity, kPeekSlots);
  read_slots(most);
  check(clFinish(queue.get()), "clFinish(peaks)");
  int needed = 0;
  for (cl_int &c : host_counts) {
    c = std::min<cl_int>(c, capacity);
    needed = std::max<int>(needed, c);
  }
  if (needed > most) {
    most = needed;
    read_slots(most);
    check(clFinish(queue.get()), "clFinish(peaks)");
  }

  // The slots come in arbitrary order (atomics): back to raster order, then
  // the CPU step's plateau rule and cap.
  std::vector<steps::PeakCandidate> candidates;
  for (int p = 0; p < parts; ++p) {
    candidates.clear();
    for (int s = 0; s < host_counts[p]; ++s) {
      const int cell = host_cells[p * most + s];
      const float *f = &host_found[(static_cast<size_t>(p) * most + s) * 4];
      steps::PeakCandidate c;
      c.y = cell / t.width, c.x = cell % t.width;
      c.refined_x = f[0], c.refined_y = f[1], c.value = f[2];
      c.on_plateau = f[3] != 0.f;
      candidates.push_back(c);
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const steps::PeakCandidate &a, const steps::PeakCandidate &b) {
                return a.y != b.y ? a.y < b.y : a.x < b.x;
              });
    const steps::MapView map{t.channel(model.layout.heatmap_offset + p), t.height, t.width,
                             t.row_stride, t.col_stride};
    steps::select_peaks(map, params.max_peaks_per_part, &candidates);
    (*out)[p] = steps::to_peaks(candidates);
  }
}

void OpenClPostprocessor::Impl::run_limbs(const ModelDef &model, const TensorView &t,
                                          const std::vector<std::vector<Peak>> &peaks,
                                          const ParseParams &params, float stride,
                                          std::vector<Connection> *out) {
  out->clear();
  const int parts = model.num_parts();
  // Flatten the peaks (x, y, score, 0) with one offset per part.
  std::vector<int> part_offset(parts + 1, 0);
  for (int p = 0; p < parts; ++p) {
    part_offset[p + 1] =
        part_offset[p] + static_cast<int>(p < static_cast<int>(peaks.size()) ? peaks[p].size() : 0);
  }
  host_peaks.resize(static_cast<size_t>(std::max(1, part_offset[parts])) * 4);
  for (int p = 0; p < parts && p < static_cast<int>(peaks.size()); ++p) {
    for (size_t i = 0; i < peaks[p].size(); ++i) {
      float *f = &host_peaks[(part_offset[p] + i) * 4];
      f[0] = peaks[p][i].x;
      f[1] = peaks[p][i].y;
      f[2] = peaks[p][i].score;
      f[3] = 0.f;
    }
  }
  const int num_limbs = static_cast<int>(model.limbs.size());
  host_limbs.assign(static_cast<size_t>(std::max(1, num_limbs)) * kLimbFields, 0);
  int total = 0;
  for (int l = 0; l < num_limbs; ++l) {
    const LimbDef &def = model.limbs[l];
    const int na = part_offset[def.part_a + 1] - part_offset[def.part_a];
    const int nb = part_offset[def.part_b + 1] - part_offset[def.part_b];
    cl_int *f = &host_limbs[l * kLimbFields];
    f[0] = model.layout.paf_offset + def.paf_x;
    f[1] = model.layout.paf_offset + def.paf_y;
    f[2] = part_offset[def.part_a];
    f[3] = na;
    f[4] = part_offset[def.part_b];
    f[5] = nb;
    f[6] = total;
    total += na * nb;
  }
  if (total == 0) {
    check(clFinish(queue.get()), "clFinish");  // the upload reads the caller's memory
    return;
  }

  cl_context ctx = context.get();
  const size_t peak_bytes = host_peaks.size() * sizeof(cl_float);
  const size_t limb_bytes = host_limbs.size() * sizeof(cl_int);
  peak_buf.ensure(ctx, peak_bytes, CL_MEM_READ_ONLY);
  limbs.ensure(ctx, limb_bytes, CL_MEM_READ_ONLY);
  scores.ensure(ctx, total * sizeof(cl_float), CL_MEM_WRITE_ONLY);
  valid.ensure(ctx, total * sizeof(cl_uchar), CL_MEM_WRITE_ONLY);
  check(clEnqueueWriteBuffer(queue.get(), peak_buf.mem.get(), CL_FALSE, 0, peak_bytes,
                             host_peaks.data(), 0, nullptr, nullptr),
        "clEnqueueWriteBuffer(peaks)");
  check(clEnqueueWriteBuffer(queue.get(), limbs.mem.get(), CL_FALSE, 0, limb_bytes,
                             host_limbs.data(), 0, nullptr, nullptr),
        "clEnqueueWriteBuffer(limbs)");

  cl_kernel k = limbs_kernel.get();
  set_tensor_args(k, 0, t);
  const cl_int h = t.height, w = t.width, nl = num_limbs, tp = total;
  const cl_float st = stride, thr = params.paf_threshold, frac = params.min_above_fraction;
  // The CPU compares len * stride (float) with this double; the next float at
  // or above it gives the same answer for every float length.
  const double close = steps::close_peak_distance(t.height, t.width, stride);
  cl_float close_f = static_cast<cl_float>(close);
  if (static_cast<double>(close_f) < close) close_f = std::nextafter(close_f, HUGE_VALF);
  const cl_float close_score = steps::kClosePeakScore;
  cl_mem m_limbs = limbs.mem.get(), m_peaks = peak_buf.mem.get(), m_scores = scores.mem.get(),
         m_valid = valid.mem.get();
  check(clSetKernelArg(k, 5, sizeof(cl_int), &h), "clSetKernelArg");
  check(clSetKernelArg(k, 6, sizeof(cl_int), &w), "clSetKernelArg");
  check(clSetKernelArg(k, 7, sizeof(cl_mem), &m_limbs), "clSetKernelArg");
  check(clSetKernelArg(k, 8, sizeof(cl_int), &nl), "clSetKernelArg");
  check(clSetKernelArg(k, 9, sizeof(cl_mem), &m_peaks), "clSetKernelArg");
  check(clSetKernelArg(k, 10, sizeof(cl_int), &tp), "clSetKernelArg");
  check(clSetKernelArg(k, 11, sizeof(cl_float), &st), "clSetKernelArg");
  check(clSetKernelArg(k, 12, sizeof(cl_float), &thr), "clSetKernelArg");
  check(clSetKernelArg(k, 13, sizeof(cl_float), &frac), "clSetKernelArg");
  check(clSetKernelArg(k, 14, sizeof(cl_float), &close_f), "clSetKernelArg");
  check(clSetKernelArg(k, 15, sizeof(cl_float), &close_score), "clSetKernelArg");
  check(clSetKernelArg(k, 16, sizeof(cl_mem), &m_scores), "clSetKernelArg");
  check(clSetKernelArg(k, 17, sizeof(cl_mem), &m_valid), "clSetKernelArg");
  // Fixed local size, for the reason given in run_peaks (here the pair count
  // changes every frame).
  const size_t local = limbs_local;
  const size_t global = round_up(total, local);
  check(clEnqueueNDRangeKernel(queue.get(), k, 1, nullptr, &global, &local, 0, nullptr, nullptr),
        "clEnqueueNDRangeKernel(score_pairs)");
  host_scores.resize(total);
  host_valid.resize(total);
  check(clEnqueueReadBuffer(queue.get(), m_scores, CL_FALSE, 0, total * sizeof(cl_float),
                            host_scores.data(), 0, nullptr, nullptr),
        "clEnqueueReadBuffer(scores)");
  check(clEnqueueReadBuffer(queue.get(), m_valid, CL_TRUE, 0, total * sizeof(cl_uchar),
                            host_valid.data(), 0, nullptr, nullptr),
        "clEnqueueReadBuffer(valid)");

  // The kernel's pairs are numbered in the order collect_candidates visits
  // them (limb by limb, a-major, b-minor).
  int g = 0;
  *out =
      steps::collect_candidates(model, peaks, [&](int, const Peak &, const Peak &, float *score) {
        *score = host_scores[g];
        return host_valid[g++] != 0;
      });
}

OpenClPostprocessor::OpenClPostprocessor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenClPostprocessor::~OpenClPostprocessor() = default;

std::unique_ptr<OpenClPostprocessor> OpenClPostprocessor::create(std::string *error) {
  auto impl = std::make_unique<Impl>();
  std::string why;
  if (!choose_device(&impl->device, &why)) {
    if (error) *error = why;
    return nullptr;
  }
  try {
    cl_int err = CL_SUCCESS;
    cl_context_properties props[] = {
        CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(impl->device.platform), 0};
    impl->context.reset(clCreateContext(props, 1, &impl->device.device, nullptr, nullptr, &err));
    check(err, "clCreateContext");
    impl->queue.reset(clCreateCommandQueue(impl->context.get(), impl->device.device, 0, &err));
    check(err, "clCreateCommandQueue");

    const char *sources[] = {cl_sources::kCommonCl, cl_sources::kPeaksCl, cl_sources::kLimbsCl};
    impl->program.reset(clCreateProgramWithSource(impl->context.get(), 3, sources, nullptr, &err));
    check(err, "clCreateProgramWithSource");
    // No fast-math options: the kernels must round exactly like the CPU.
    const auto t0 = std::chrono::steady_clock::now();
    // The sample-count bounds come from the CPU step's constants.
    const std::string options =
        "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt -DMIN_LIMB_SAMPLES=" +
        std::to_string(steps::kMinLimbSamples) +
        " -DMAX_LIMB_SAMPLES=" + std::to_string(steps::kMaxLimbSamples);
    err = clBuildProgram(impl->program.get(), 1, &impl->device.device, options.c_str(), nullptr,
                         nullptr);
    impl->build_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (err != CL_SUCCESS) {
      size_t size = 0;
      clGetProgramBuildInfo(impl->program.get(), impl->device.device, CL_PROGRAM_BUILD_LOG, 0,
                            nullptr, &size);
      std::string log(size, '\0');
      clGetProgramBuildInfo(impl->program.get(), impl->device.device, CL_PROGRAM_BUILD_LOG, size,
                            log.data(), nullptr);
      while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
      throw ClFailure{std::string("building the OpenCL kernels for ") + impl->device.name +
                      " failed (" + cl_error_name(err) + "): " + log};
    }
    impl->peaks_kernel.reset(clCreateKernel(impl->program.get(), "find_peaks", &err));
    check(err, "clCreateKernel(find_peaks)");
    impl->limbs_kernel.reset(clCreateKernel(impl->program.get(), "score_pairs", &err));
    check(err, "clCreateKernel(score_pairs)");
    size_t max_peaks_wg = 0, max_limbs_wg = 0;
    check(
        clGetKernelWorkGroupInfo(impl->peaks_kernel.get(), impl->device.device,
                                 CL_KERNEL_WORK_GROUP_SIZE, sizeof(size_t), &max_peaks_wg, nullptr),
        "clGetKernelWorkGroupInfo(find_peaks)");
    check(
        clGetKernelWorkGroupInfo(impl->limbs_kernel.get(), impl->device.device,
                                 CL_KERNEL_WORK_GROUP_SIZE, sizeof(size_t), &max_limbs_wg, nullptr),
        "clGetKernelWorkGroupInfo(score_pairs)");
    impl->limbs_local = std::max<size_t>(1, std::min(kWorkGroup, max_limbs_wg));
    // 16 x 4, or 16 x 1 and smaller on a device that allows less.
    const size_t wg = std::max<size_t>(1, std::min(kWorkGroup, max_peaks_wg));
    impl->peaks_local[0] = std::min<size_t>(16, wg);
    impl->peaks_local[1] = std::max<size_t>(1, wg / impl->peaks_local[0]);
  } catch (const ClFailure &f) {
    if (error) *error = "OpenCL device " + impl->device.name + ": " + f.what;
    return nullptr;
  }
  return std::unique_ptr<OpenClPostprocessor>(new OpenClPostprocessor(std::move(impl)));
}

bool OpenClPostprocessor::find_peaks(const ModelDef &model, const TensorView &tensor,
                                     const ParseParams &params,
                                     std::vector<std::vector<Peak>> *peaks, std::string *error) {
  if (ParseResult r = validate_parse_input(model, tensor, CellTransform{}, params, 8.f); !r.ok()) {
    if (error) *error = r.error;
    return false;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  try {
    impl_->upload_tensor(tensor);
    impl_->run_peaks(model, tensor, params, peaks);
  } catch (const ClFailure &f) {
    impl_->drain();
    if (error) *error = f.what;
    return false;
  }
  return true;
}

bool OpenClPostprocessor::score_candidates(const ModelDef &model, const TensorView &tensor,
                                           const std::vector<std::vector<Peak>> &peaks,
                                           const ParseParams &params, float stride,
                                           std::vector<Connection> *candidates,
                                           std::string *error) {
  if (ParseResult r = validate_parse_input(model, tensor, CellTransform{}, params, stride);
      !r.ok()) {
    if (error) *error = r.error;
    return false;
  }
  if (static_cast<int>(peaks.size()) != model.num_parts()) {
    if (error) {
      *error = "expected one peak list per part (" + std::to_string(model.num_parts()) + "), got " +
               std::to_string(peaks.size());
    }
    return false;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  try {
    impl_->upload_tensor(tensor);
    impl_->run_limbs(model, tensor, peaks, params, stride, candidates);
  } catch (const ClFailure &f) {
    impl_->drain();
    if (error) *error = f.what;
    return false;
  }
  return true;
}

ParseResult OpenClPostprocessor::parse(const ModelDef &model, const TensorView &tensor,
                                       const CellTransform &transform, const ParseParams &params,
                                       float stride) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  try {
    ParseResult result = steps::run_chain(
        model, tensor, transform, params, stride,
        [&] {
          std::vector<std::vector<Peak>> peaks;
          impl_->upload_tensor(tensor);
          impl_->run_peaks(model, tensor, params, &peaks);
          return peaks;
        },
        [&](const std::vector<std::vector<Peak>> &peaks) {
          std::vector<Connection> candidates;
          impl_->run_limbs(model, tensor, peaks, params, stride, &candidates);
          return candidates;
        });
    if (result.ok()) impl_->device_error.clear();
    return result;
  } catch (const ClFailure &f) {
    impl_->drain();
    // The frame must still come out right: the CPU path is the reference.
    impl_->device_error = impl_->device.name + ": " + f.what;
    return pose::parse(model, tensor, transform, params, stride);
  }
}

const std::string &OpenClPostprocessor::device_name() const { return impl_->device.name; }
bool OpenClPostprocessor::device_is_gpu() const { return impl_->device.is_gpu; }
double OpenClPostprocessor::build_ms() const { return impl_->build_ms; }
std::string OpenClPostprocessor::device_error() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->device_error;
}

#endif  // POSE_HAVE_OPENCL

}  // namespace pose
