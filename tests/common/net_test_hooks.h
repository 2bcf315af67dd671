// Test-only access to the network layer: what tests and benchmarks need that
// the elements never do. Not installed, not in lib/.
#pragma once

#include <memory>
#include <opencv2/dnn.hpp>
#include <string>

#include "pose/net/engine.h"
#include "pose/net/net_runner.h"

namespace pose {

struct NetRunnerTestAccess {
  // Forward of the blob prepared by the last run() (first scale), nothing
  // else: the baseline for overhead measurements.
  static bool forward_last_blob(NetRunner &runner, cv::Mat *out, std::string *error) {
    for (NetRunner::Instance &i : runner.instances_)
      if (i.width == runner.last_width_ && i.height == runner.last_height_ &&
          !runner.blobs_.empty() && !runner.blobs_[0].empty())
        return i.engine->forward(runner.blobs_[0], out, error);
    *error = "run() has not prepared a blob yet";
    return false;
  }
};

}  // namespace pose

namespace pose_test {

// The network as the OpenCV DNN engine reads it (pose::net::read_opencv_net).
inline cv::dnn::Net load_network(const std::string &model_file, const std::string &model_config,
                                 std::string *error, const pose::LoadOptions &load = {}) {
  pose::net::ModelSource model;
  model.file = model_file;
  model.config = model_config;
  model.import = load;
  return pose::net::read_opencv_net(model, error);
}

// NetRunner::create for a model file with the given settings.
inline std::unique_ptr<pose::NetRunner> make_runner(const std::string &model_file,
                                                    pose::RunnerConfig config, std::string *error,
                                                    const pose::LoadOptions &load = {},
                                                    pose::CreateFailure *failure = nullptr) {
  config.model_file = model_file;
  config.load = load;
  return pose::NetRunner::create(config, error, failure);
}

// NetRunner::create for a Graph in memory.
inline std::unique_ptr<pose::NetRunner> make_runner(const pose::net::Graph &graph,
                                                    pose::RunnerConfig config, std::string *error,
                                                    pose::CreateFailure *failure = nullptr) {
  config.graph = std::make_shared<const pose::net::Graph>(graph);
  return pose::NetRunner::create(config, error, failure);
}

}  // namespace pose_test
