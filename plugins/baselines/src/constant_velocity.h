#pragma once
// ConstantVelocityModel ("cv"): every agent keeps its recent velocity.
#include <map>
#include <string>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/schema.h>

namespace zoo::baselines {

class ConstantVelocityModel : public Model {
 public:
  // Keys: frames (int >= 1, default 1): how many of the agent's last
  // observed history frames the velocity is averaged over.
  explicit ConstantVelocityModel(const Config& config);
  static Schema schema();
  ~ConstantVelocityModel() override;

  std::string name() const override { return "cv"; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  std::map<std::string, std::string> notes() const override {
    return {{"point", frames_ == 1 ? std::string("the last observed velocity, held")
                                   : "the mean velocity of the last " + std::to_string(frames_) +
                                         " observed frames, held"}};
  }

 private:
  int64_t frames_;
};

}  // namespace zoo::baselines
