// Writes the text graph of a TensorFlow frozen graph, as the loader does
// before patching it (cv::dnn::writeTextGraph), as a seed for
// fuzz_tf_graph_patch.
//   make_tf_seeds MODEL.pb OUT.pbtxt
#include <opencv2/dnn.hpp>

int main(int argc, char **argv) {
  if (argc != 3) return 2;
  try {
    cv::dnn::writeTextGraph(argv[1], argv[2]);
  } catch (const cv::Exception &) {
    return 1;
  }
  return 0;
}
