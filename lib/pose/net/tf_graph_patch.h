// Rewrites the text form of a TensorFlow frozen graph so that OpenCV 4.6 DNN
// can import it.
//
// tf-pose-estimation's and other TF OpenPose graphs upsample a feature map with
// ResizeBilinear (or ResizeNearestNeighbor) whose size is computed at run time:
//   Shape(other) -> StridedSlice -> Resize(x, size)
// OpenCV 4.6's importer only accepts a constant size or the 3-input
// "constant zoom" form. The patch replaces the size input by two Const zoom
// factors (the ratio of the two tensors' strides, found by walking the graph's
// Conv/Pool strides from the input), removes the Shape/StridedSlice nodes when
// nothing else reads them, and removes all other Const nodes from the text (the
// importer takes their values from the binary graph). No OpenCV or GStreamer
// types here: text in, text out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pose {

struct TfGraphPatchResult {
  bool ok = false;
  std::string text;                  // the patched graph text (valid when ok)
  std::vector<std::string> patched;  // names of the resize nodes rewritten
  std::vector<int> zoom_factors;     // the zoom given to each of them
  std::string error;                 // why not ok
};

// Patches `graph_text` (as written by cv::dnn::writeTextGraph). A graph without
// the pattern comes back ok with `patched` empty and the text unchanged except
// for the removed Const nodes.
TfGraphPatchResult patch_tf_text_graph(std::string_view graph_text);

}  // namespace pose
