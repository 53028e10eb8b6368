#include "lcts/viewfactor/exchange.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace lcts {

ExchangeResult solve_exchange(const ViewFactorMatrix& m,
                              std::span<const double> temperature,
                              std::span<const double> emissivity, double ambient) {
    const std::size_t n = m.size();
    if (temperature.size() != n || emissivity.size() != n)
        throw std::invalid_argument("one temperature and emissivity per surface needed");
    if (!(ambient >= 0.0 && std::isfinite(ambient)))
        throw std::invalid_argument("ambient temperature must be finite and >= 0");
    for (std::size_t i = 0; i < n; ++i) {
        if (!(temperature[i] >= 0.0 && std::isfinite(temperature[i])))
            throw std::invalid_argument("temperatures must be finite and >= 0 K");
        if (!(emissivity[i] >= 0.0 && emissivity[i] <= 1.0))
            throw std::invalid_argument("emissivities must lie in [0, 1]");
    }
    const double e_amb = kStefanBoltzmann * std::pow(ambient, 4);
    // (I − diag(1 − ε) F) J = ε σ T⁴ + (1 − ε)(1 − row sum) σ T_amb⁴
    const int k = static_cast<int>(n);
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(k, k);
    Eigen::VectorXd b(k);
    std::vector<double> rest(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double rho = 1.0 - emissivity[i];
        for (std::size_t j = 0; j < n; ++j) {
            a(static_cast<int>(i), static_cast<int>(j)) -= rho * m.f(i, j);
            rest[i] -= m.f(i, j);
        }
        rest[i] = std::max(0.0, rest[i]);
        b[static_cast<int>(i)] =
            emissivity[i] * kStefanBoltzmann * std::pow(temperature[i], 4) +
            rho * rest[i] * e_amb;
    }
    const Eigen::VectorXd j = a.partialPivLu().solve(b);
    ExchangeResult r;
    r.radiosity.assign(j.data(), j.data() + k);
    r.net_flow.resize(n);
    r.net_flux.resize(n);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        double h = rest[i] * e_amb;
        for (std::size_t l = 0; l < n; ++l) h += m.f(i, l) * r.radiosity[l];
        r.net_flux[i] = r.radiosity[i] - h;
        r.net_flow[i] = m.area[i] * r.net_flux[i];
        total += r.net_flow[i];
    }
    r.to_surroundings = total;
    return r;
}

}  // namespace lcts
