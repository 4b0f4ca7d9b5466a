#include <ldemfem/coupling/hybrid_model_impl.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <map>
#include <stdexcept>
#include <vector>

/**
 * @file
 * The static solves of the tests (HybridModel::static_stiffness(),
 * static_platen_rotations(), linear_force_residual()): the linear coupled
 * system on the reference configuration, on one rank, with Eigen.
 */

namespace ldemfem
{
  namespace coupling
  {
    using time_integration::DofKind;

    namespace
    {
      using Triplet = Eigen::Triplet<double>;
      using SpMat   = Eigen::SparseMatrix<double>;
    } // namespace

    /**
     * The linear coupled system on the reference configuration: all DOFs
     * (lattice, far field 0, far field 1) = P (unknowns, grip), where the
     * unknowns are the free FE DOFs and the free lattice DOFs that are not
     * bridged, a bridged free lattice DOF is N times the FE DOFs (the
     * constraint u_lat = N u_fe), and the last column is the displacement
     * of the driven FE DOFs. K is block diagonal: the weighted lattice
     * (k n n^T per bar) and the two weighted far fields.
     */
    struct HybridModel::ReducedSystem
    {
      SpMat                            P, K_lattice, K;
      long                             n_unknowns = 0;
      std::size_t                      n_lattice = 0, n_fe0 = 0;
      std::array<std::vector<long>, 2> fe_index;
      std::vector<long>                lattice_index;
      /// The column of each far field's platen rotation (rotating grips:
      /// the lower one's lower face, the upper one's upper face); -1 where
      /// there is none.
      std::array<long, 2> platen_column{{-1, -1}};

      std::size_t
      fe_row(const unsigned int o, const std::size_t i) const
      {
        return n_lattice + (o == 0 ? 0 : n_fe0) + i;
      }
    };

    HybridModel::ReducedSystem
    HybridModel::reduced_system() const
    {
      if (impl->distributed())
        throw std::logic_error("HybridModel: the static solves of the tests "
                               "run on one MPI rank");
      const auto             &dyn = impl->dyn;
      const lattice::Lattice &lat = dyn.lattice;
      ReducedSystem           S;
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto &f = *impl->far[o];
        S.fe_index[o].assign(f.inverse_mass.size(), -1);
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (f.dof_kind(i) == DofKind::free)
            S.fe_index[o][i] = S.n_unknowns++;
      }
      std::vector<bool> bridged_dof(lat.n_dofs(), false);
      for (unsigned int o = 0; o < 2; ++o)
        for (const std::size_t i : impl->rows[o])
          bridged_dof[i] = true;
      S.lattice_index.assign(lat.n_dofs(), -1);
      for (std::size_t i = 0; i < lat.n_dofs(); ++i)
        if (dyn.dof_kind(i) == DofKind::free && !bridged_dof[i])
          S.lattice_index[i] = S.n_unknowns++;
      // One rotation per tilting platen (at most one per far field: the
      // lower one's lower face, the upper one's upper face).
      for (unsigned int o = 0; o < 2; ++o)
        if (impl->far[o]->n_platens() > 0)
          S.platen_column[o] = S.n_unknowns++;
      const long one = S.n_unknowns;
      // Where each driven FE DOF's motion is (fe::FarField::driven_motions()).
      std::array<std::map<std::size_t, std::size_t>, 2> driven_index;
      for (unsigned int o = 0; o < 2; ++o)
        for (std::size_t k = 0; k < impl->far[o]->driven_motions().size(); ++k)
          driven_index[o][impl->far[o]->driven_motions()[k].dof] = k;

      S.n_lattice                = lat.n_dofs();
      S.n_fe0                    = S.fe_index[0].size();
      const std::size_t    n_all = S.n_lattice + S.n_fe0 + S.fe_index[1].size();
      std::vector<Triplet> p;
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto &f = *impl->far[o];
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (S.fe_index[o][i] >= 0)
            p.emplace_back(S.fe_row(o, i), S.fe_index[o][i], 1.0);
        // A driven DOF moves as a U + r theta (u = U off a platen).
        for (const auto &m : f.driven_motions())
        {
          if (m.factor != 0.0)
            p.emplace_back(S.fe_row(o, m.dof), one, m.factor);
          if (m.platen != fe::FarField::no_platen)
            p.emplace_back(S.fe_row(o, m.dof), S.platen_column[o], m.lever);
        }
        for (const MatrixEntry &e : impl->interpolation[o])
        {
          const std::size_t i = impl->rows[o][e.row];
          if (dyn.dof_kind(i) != DofKind::free)
            continue;
          const std::size_t j = impl->columns[o][e.column]; // one rank
          if (S.fe_index[o][j] >= 0)
            p.emplace_back(i, S.fe_index[o][j], e.value);
          else if (f.dof_kind(j) == DofKind::driven)
          {
            const auto &m = f.driven_motions()[driven_index[o].at(j)];
            if (m.factor != 0.0)
              p.emplace_back(i, one, e.value * m.factor);
            if (m.platen != fe::FarField::no_platen)
              p.emplace_back(i, S.platen_column[o], e.value * m.lever);
          }
        }
      }
      for (std::size_t i = 0; i < S.n_lattice; ++i)
        if (S.lattice_index[i] >= 0)
          p.emplace_back(i, S.lattice_index[i], 1.0);
      S.P.resize(n_all, S.n_unknowns + 1);
      S.P.setFromTriplets(p.begin(), p.end());

      std::vector<Triplet> k;
      for (std::size_t b = 0; b < lat.n_bars(); ++b)
      {
        const std::size_t a = lat.bar_nodes[2 * b];
        const std::size_t c = lat.bar_nodes[2 * b + 1];
        double            n[3];
        for (unsigned int d = 0; d < 3; ++d)
          n[d] = (lat.reference_position[3 * c + d]
                  - lat.reference_position[3 * a + d])
                 / lat.rest_length(b);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
          {
            const double v = dyn.bar_states().stiffness()[b] * n[i] * n[j];
            k.emplace_back(3 * a + i, 3 * a + j, v);
            k.emplace_back(3 * c + i, 3 * c + j, v);
            k.emplace_back(3 * a + i, 3 * c + j, -v);
            k.emplace_back(3 * c + i, 3 * a + j, -v);
          }
      }
      S.K_lattice.resize(n_all, n_all);
      S.K_lattice.setFromTriplets(k.begin(), k.end());
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto              &f = *impl->far[o];
        std::vector<std::size_t> columns;
        std::vector<double>      values;
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
        {
          f.stiffness_row(i, columns, values);
          for (std::size_t j = 0; j < columns.size(); ++j)
            k.emplace_back(S.fe_row(o, i), S.fe_row(o, columns[j]), values[j]);
        }
      }
      S.K.resize(n_all, n_all);
      S.K.setFromTriplets(k.begin(), k.end());
      return S;
    }

    std::pair<double, std::array<double, 2>>
    HybridModel::static_solve() const
    {
      const ReducedSystem          S   = reduced_system();
      const long                   n   = S.n_unknowns;
      const SpMat                  R   = S.P.transpose() * S.K * S.P;
      const SpMat                  A   = R.topLeftCorner(n, n);
      const Eigen::VectorXd        rhs = -R.block(0, n, n, 1).toDense();
      Eigen::SimplicialLDLT<SpMat> solver(A);
      if (solver.info() != Eigen::Success)
        throw std::runtime_error("HybridModel: static solve failed");
      Eigen::VectorXd x(n + 1);
      x.head(n)                      = solver.solve(rhs);
      x[n]                           = 1.0;
      const Eigen::VectorXd force    = -(S.K * (S.P * x));
      double                reaction = 0.0;
      for (const std::size_t i :
           impl->far[0]->face_dof_indices(fe::Face::bottom, 1))
        reaction += force[S.fe_row(0, i)];
      std::array<double, 2> rotation{{0.0, 0.0}};
      for (unsigned int o = 0; o < 2; ++o)
        if (S.platen_column[o] >= 0)
          rotation[o] = x[S.platen_column[o]];
      return {reaction, rotation};
    }

    double
    HybridModel::static_stiffness() const
    {
      return static_solve().first;
    }

    std::array<double, 2>
    HybridModel::static_platen_rotations() const
    {
      return static_solve().second;
    }

    std::size_t
    HybridModel::n_platens() const
    {
      return impl->far[0]->n_platens() + impl->far[1]->n_platens();
    }

    double
    HybridModel::far_field_strain() const
    {
      return std::max(impl->far[0]->largest_principal_strain(),
                      impl->far[1]->largest_principal_strain());
    }

    double
    HybridModel::platen_rotation(const std::size_t p) const
    {
      const fe::FarField &f = *impl->far.at(p);
      if (f.n_platens() == 0)
        throw std::out_of_range("HybridModel: no platen " + std::to_string(p));
      return f.platen_rotation(0);
    }

    std::array<double, 2>
    HybridModel::linear_force_residual() const
    {
      const ReducedSystem S   = reduced_system();
      const auto         &dyn = impl->dyn;
      Eigen::VectorXd     x   = Eigen::VectorXd::Zero(S.n_unknowns + 1);
      for (std::size_t i = 0; i < S.n_lattice; ++i)
        if (S.lattice_index[i] >= 0)
          x[S.lattice_index[i]]
            = dyn.position[i] - dyn.lattice.reference_position[i];
      for (unsigned int o = 0; o < 2; ++o)
      {
        const auto   &f = *impl->far[o];
        const double *u = f.displacement.begin();
        for (std::size_t i = 0; i < S.fe_index[o].size(); ++i)
          if (S.fe_index[o][i] >= 0)
            x[S.fe_index[o][i]] = u[i];
        // The grip's U from a DOF it moves, u = a U + r theta; the
        // platens' rotations.
        for (const auto &m : f.driven_motions())
          if (m.platen == fe::FarField::no_platen)
            x[S.n_unknowns] = u[m.dof];
          else if (m.factor != 0.0)
            x[S.n_unknowns]
              = (u[m.dof] - m.lever * f.platen_rotation(m.platen)) / m.factor;
        if (S.platen_column[o] >= 0)
          x[S.platen_column[o]] = f.platen_rotation(0);
      }
      const Eigen::VectorXd all = S.P * x;
      const Eigen::VectorXd r   = S.P.transpose() * (S.K * all);
      const Eigen::VectorXd l   = S.P.transpose() * (S.K_lattice * all);
      return {{r.head(S.n_unknowns).cwiseAbs().maxCoeff(),
               l.head(S.n_unknowns).cwiseAbs().maxCoeff()}};
    }

  } // namespace coupling
} // namespace ldemfem
