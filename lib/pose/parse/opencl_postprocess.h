// The data-parallel post-processing steps on an OpenCL device: peak finding
// with sub-cell refinement over all part heatmaps, and the PAF line integral of
// every candidate limb pair. The greedy association stays on the CPU (it is
// sequential by nature), so OpenClPostprocessor::parse() gives the same people
// as pose::parse() on the same tensor (keypoints within 1e-3 cells, scores
// within 1e-5; tests/opencl checks both on synthetic and real network output).
//
// The CPU path (parse.h) is the reference; this is the second backend behind
// the same signature (docs/OPENCL.md has the design and the measurements: on
// PoCL with 2 CPU cores the OpenCL path is slower than the CPU path, so
// "auto" should pick the CPU there). Plain C++, no GStreamer or OpenCL types
// in this header: it builds, and reports "not built with OpenCL", without the
// OpenCL headers.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pose/parse/parse.h"

namespace pose {

// True when this build has OpenCL support and at least one OpenCL device can
// be opened. Otherwise false, and *why (if given) says what is missing in words
// a user can act on (no OpenCL in the build, no ICD/platform, no device).
bool opencl_available(std::string *why = nullptr);
// True if the device create() would choose is a GPU (cheap: no context, no
// kernel build). poseparse device=auto uses OpenCL only then: on CPU devices
// (PoCL) the measurements in docs/OPENCL.md show the CPU path faster.
bool opencl_device_is_gpu();

// Which device create() picks: $GST_POSE_OPENCL_DEVICE (a case-insensitive
// substring of "<platform> <device>", e.g. "pocl" or "nvidia"), else the first
// GPU, else the first device of any type.
class OpenClPostprocessor {
 public:
  // Opens the device, creates the context, queue and programs once (the
  // kernel build is the expensive part: see build_ms()). Returns nullptr and
  // sets *error when OpenCL is not built in, there is no device, or the
  // kernels fail to build (the build log is included).
  static std::unique_ptr<OpenClPostprocessor> create(std::string *error);
  ~OpenClPostprocessor();
  OpenClPostprocessor(const OpenClPostprocessor &) = delete;
  OpenClPostprocessor &operator=(const OpenClPostprocessor &) = delete;

  // Same contract as pose::parse(): validation errors give the same status.
  // Device buffers are reused across calls and only grow. If the device fails
  // at run time (out of resources, lost device), the frame is computed by the
  // CPU path instead, so the result is still right; device_error() then says
  // what happened and stays set until the next successful device run.
  // Not thread-safe for concurrent calls on one object (calls are serialised
  // by an internal mutex); use one object per streaming thread.
  ParseResult parse(const ModelDef &model, const TensorView &tensor, const CellTransform &transform,
                    const ParseParams &params, float stride = 8.f);

  // The two device steps on their own, for tests and benchmarks. find_peaks
  // fills one vector per part (as pose::find_peaks for each heatmap channel);
  // score_candidates gives the candidate connections exactly as the CPU step
  // builds them for pose::associate. Both return false and set *error on a
  // device failure.
  bool find_peaks(const ModelDef &model, const TensorView &tensor, const ParseParams &params,
                  std::vector<std::vector<Peak>> *peaks, std::string *error);
  bool score_candidates(const ModelDef &model, const TensorView &tensor,
                        const std::vector<std::vector<Peak>> &peaks, const ParseParams &params,
                        float stride, std::vector<Connection> *candidates, std::string *error);

  // "<platform>: <device>", e.g. "Portable Computing Language: pthread-...".
  const std::string &device_name() const;
  // CL_DEVICE_TYPE_GPU: the only kind of device where "auto" might one day
  // prefer this path (on CPU devices such as PoCL it is measured slower).
  bool device_is_gpu() const;
  // Wall time create() spent building the programs (milliseconds); PoCL caches
  // compiled kernels on disk, so a second process usually builds much faster.
  double build_ms() const;
  // Empty unless the last parse() fell back to the CPU (see parse()).
  std::string device_error() const;

 private:
  struct Impl;
  explicit OpenClPostprocessor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pose
