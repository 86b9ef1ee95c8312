// Material points as a struct of arrays: one contiguous array per field, reached by name.
#pragma once
#include <cstdint>
#include <vector>
#include "materia/core/types.hpp"

#include "materia/core/vec.hpp"

namespace materia::inline MATERIA_NS::particles {

/// All particles of a run. Every array has size(); fields are in SI units, current configuration
/// unless named otherwise.
template <int D>
struct ParticleSet {
  std::vector<Index> id;                  ///< stable id, from the scene's seeding order
  std::vector<std::int32_t> body;         ///< index of the body in the scene
  std::vector<std::int32_t> material;     ///< index of the material in the scene
  std::vector<Real> mass;                 ///< kg (2D: per metre of depth)
  std::vector<Real> volume0;              ///< m^3, reference volume V0
  std::vector<Vec<D>> position;           ///< m, x
  std::vector<Vec<D>> position0;          ///< m, X (reference position)
  std::vector<Vec<D>> velocity;           ///< m/s, v
  std::vector<Mat<D>> affine;             ///< 1/s, APIC/MLS affine velocity C_p (zero for PIC/FLIP)
  std::vector<Mat<D>> velocity_gradient;  ///< 1/s, L = grad v from the grid (last step)
  std::vector<Mat<D>> deformation;        ///< F, deformation gradient
  std::vector<Mat<D>> stress;             ///< Pa, Cauchy stress sigma (in-plane part in 2D)
  std::vector<Mat<D>> domain0;            ///< m, half-domain vectors r_a^0 as columns (GIMP, CPDI only)
  std::vector<Vec<D>> body_force;         ///< m/s^2, body force per unit mass (only with loads)
  std::vector<Real> strain_energy;        ///< J, stored energy of the particle V0 W
  std::vector<Real> dissipated_energy;    ///< J, energy dissipated by viscosity so far

  /// Whether domain0 is stored (the shapes that read a particle domain: gimp, cpgimp, cpdi).
  bool keep_domain = true;

  std::size_t size() const { return id.size(); }
  Real volume(std::size_t i) const { return volume0[i] * det(deformation[i]); }

  /// Append one particle at rest, unstressed.
  void add(Index pid, int body_index, int material_index, Real m, Real v0, const Vec<D>& x, const Vec<D>& v,
           const Mat<D>& half_domain) {
    id.push_back(pid);
    body.push_back(body_index);
    material.push_back(material_index);
    mass.push_back(m);
    volume0.push_back(v0);
    position.push_back(x);
    position0.push_back(x);
    velocity.push_back(v);
    affine.push_back(Mat<D>{});
    velocity_gradient.push_back(Mat<D>{});
    deformation.push_back(Mat<D>::identity());
    stress.push_back(Mat<D>{});
    if (keep_domain) domain0.push_back(half_domain);
    strain_energy.push_back(0);
    dissipated_energy.push_back(0);
  }

  /// Bytes held per particle (for the memory estimate), with the optional domain.
  static constexpr std::size_t bytes_per_particle() {
    return sizeof(Index) + 2 * sizeof(std::int32_t) + 4 * sizeof(Real) + 3 * sizeof(Vec<D>) + 5 * sizeof(Mat<D>);
  }

  /// Reorder every array: new particle j is old particle order[j] (a permutation). In place, by
  /// following the permutation's cycles, so no array is ever held twice.
  void permute(const std::vector<std::uint32_t>& order) {
    auto apply = [&](auto& v) {
      if (v.size() != order.size()) return;  // an optional array that is not stored
      std::vector<bool> done(order.size());
      for (std::size_t j = 0; j < order.size(); ++j) {
        if (done[j]) continue;
        auto first = v[j];
        std::size_t k = j;
        while (true) {
          done[k] = true;
          const std::size_t next = order[k];
          if (next == j) break;
          v[k] = v[next];
          k = next;
        }
        v[k] = first;
      }
    };
    // The arrays are independent: permute them concurrently.
#pragma omp parallel for schedule(dynamic, 1)
    for (int f = 0; f < 16; ++f) {
      switch (f) {
        case 0: apply(id); break;
        case 1: apply(body); break;
        case 2: apply(material); break;
        case 3: apply(mass); break;
        case 4: apply(volume0); break;
        case 5: apply(position); break;
        case 6: apply(position0); break;
        case 7: apply(velocity); break;
        case 8: apply(affine); break;
        case 9: apply(velocity_gradient); break;
        case 10: apply(deformation); break;
        case 11: apply(stress); break;
        case 12: apply(domain0); break;
        case 13: apply(body_force); break;
        case 14: apply(strain_energy); break;
        default: apply(dissipated_energy); break;
      }
    }
  }
};

}  // namespace materia::inline MATERIA_NS::particles
