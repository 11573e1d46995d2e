#include "bfar/odometry/cost_model.hpp"

#include <type_traits>
#include <vector>

#include "bfar/odometry/costs.hpp"

namespace bfar::odometry {
namespace {

// What each cost reads of the pair (costs.hpp: p, q, and n or U).
void bind(PointToLineCost& f, const SurfacePoint& source, const SurfacePoint& target) noexcept {
  f.set(source.mean, target.mean, target.normal);
}
void bind(PointToPointCost& f, const SurfacePoint& source, const SurfacePoint& target) noexcept {
  f.set(source.mean, target.mean);
}
void bind(PointToDistributionCost& f, const SurfacePoint& source,
          const SurfacePoint& target) noexcept {
  f.set(source.mean, target.mean, target.sqrt_info);
}

template <class Cost, int kResiduals>
class PooledCostModel final : public CostModel {
  static_assert(std::is_base_of_v<ceres::SizedCostFunction<kResiduals, 3>, Cost>);
  static_assert(kResiduals <= kMaxResiduals);

 public:
  int residual_size() const noexcept override { return kResiduals; }

  ceres::CostFunction* cost(std::size_t m, const SurfacePoint& source,
                            const SurfacePoint& target) override {
    while (pool_.size() <= m) pool_.push_back(std::make_unique<Cost>());
    bind(*pool_[m], source, target);
    return pool_[m].get();
  }

 protected:
  const ceres::CostFunction& object(std::size_t m) const noexcept override { return *pool_[m]; }

 private:
  // unique_ptr: Ceres keeps pointers to the objects, which must not move
  // when the pool grows.
  std::vector<std::unique_ptr<Cost>> pool_;
};

}  // namespace

double CostModel::squared_norm(std::size_t m, const double* x) const {
  const double* parameters[] = {x};
  double residual[kMaxResiduals] = {};
  object(m).Evaluate(parameters, residual, nullptr);
  double norm2 = 0.0;
  for (int k = 0; k < residual_size(); ++k) norm2 += residual[k] * residual[k];
  return norm2;
}

std::unique_ptr<CostModel> make_cost_model(CostKind kind) {
  switch (kind) {
    case CostKind::p2l:
      return std::make_unique<PooledCostModel<PointToLineCost, 1>>();
    case CostKind::p2p:
      return std::make_unique<PooledCostModel<PointToPointCost, 2>>();
    case CostKind::p2d:
      return std::make_unique<PooledCostModel<PointToDistributionCost, 2>>();
  }
  return std::make_unique<PooledCostModel<PointToPointCost, 2>>();
}

}  // namespace bfar::odometry
