#include "plantkit/pipeline/law_function.h"

#include <memory>

#include "plantkit/fitting/model.h"

namespace plantkit {

Status LawFunction(const Law& law,
                   const std::string& where,
                   std::function<double(double x)>* f) {
  std::shared_ptr<const Model> model(CreateModel(law.model));
  if (!model) {
    std::string known;
    for (const std::string& n : ModelNames())
      known += (known.empty() ? "" : ", ") + n;
    return Status::InvalidInput(where + "/model: unknown law '" + law.model +
                                "' (known: " + known + ")");
  }
  if (model->NumInputs() != 1 ||
      model->NumParameters() != static_cast<int>(law.values.size()))
    return Status::InvalidInput(
        where + "/params: model '" + law.model + "' takes " +
        std::to_string(model->NumParameters()) + " parameters, the law has " +
        std::to_string(law.values.size()));
  const std::vector<double> p = law.values;
  *f = [model, p](double x) { return model->Evaluate(&x, p.data(), nullptr); };
  return Status::Ok();
}

Status InternodeLengthFunction(const Law& law,
                               const std::string& where,
                               std::function<double(int rank)>* f) {
  if (law.y_unit != "m")
    return Status::InvalidInput(
        where + "/y_unit: '" + law.file_y_unit +
        "' is not a length (internode lengths: mm, cm, m or in)");
  if (law.x_unit != "rank")
    return Status::InvalidInput(where + "/x_unit: '" + law.x_unit +
                                "' (the internode law is by rank)");
  std::function<double(double)> g;
  Status s = LawFunction(law, where, &g);
  if (!s.ok()) return s;
  *f = [g](int rank) { return g(static_cast<double>(rank)); };
  return Status::Ok();
}

}  // namespace plantkit
