#pragma once
// Radiative exchange in a grey diffuse enclosure by the net radiation method
// (REFERENCES §8), from a view-factor matrix.

#include <span>
#include <vector>

#include "lcts/viewfactor/viewfactors.h"

namespace lcts {

/// σ in W m⁻² K⁻⁴.
inline constexpr double kStefanBoltzmann = 5.670374419e-8;

struct ExchangeResult {
    std::vector<double> radiosity;  ///< J_i, W/m²
    std::vector<double> net_flow;   ///< Q_i, W (positive: the surface loses heat)
    std::vector<double> net_flux;   ///< Q_i / A_i, W/m²
    double to_surroundings = 0.0;   ///< Σ_i Q_i: the net flow into the surroundings, W
};

/// Solves J_i = ε_i σ T_i⁴ + (1 − ε_i) H_i with the irradiation
/// H_i = Σ_j F_ij J_j + (1 − Σ_j F_ij) σ T_amb⁴ (whatever the surfaces do not
/// see is surroundings at `ambient` K), by a dense LU factorisation (Eigen),
/// and returns J and the net flows Q_i = A_i (J_i − H_i) (= A_i ε_i/(1 − ε_i)
/// (σT_i⁴ − J_i) for ε_i < 1). In a closed enclosure Σ_i Q_i = 0 up to the
/// closure error of F. `temperature` (K, >= 0) and `emissivity` (in [0, 1],
/// not all 0) have one value per surface of `m`; throws std::invalid_argument
/// otherwise.
ExchangeResult solve_exchange(const ViewFactorMatrix& m,
                              std::span<const double> temperature,
                              std::span<const double> emissivity, double ambient = 0.0);

}  // namespace lcts
