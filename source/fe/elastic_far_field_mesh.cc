#include <ldemfem/fe/elastic_far_field.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

/**
 * @file
 * ElasticFarField's meshes (the graded tensor product in 3D, the quadtree
 * in 2D), the constraint of the middle of a sliding face that is not a
 * node, and the DOF kinds, support points and face DOFs; the rest of the
 * class is in elastic_far_field.cc.
 */

namespace ldemfem
{
  namespace fe
  {
    using namespace dealii;
    using time_integration::DofKind;

    namespace
    {

      /// Sizes growing from @p first by @p growth up to @p max_size until
      /// they cover @p length, then scaled to sum to it exactly.
      std::vector<double>
      growing_steps(const double length,
                    const double first,
                    const double growth,
                    const double max_size)
      {
        std::vector<double> steps;
        if (length <= 1e-12 * first)
          return steps;
        double sum = 0.0, size = first;
        while (sum < length * (1.0 - 1e-12))
        {
          size = std::min(size * growth, max_size);
          steps.push_back(size);
          sum += size;
        }
        // Drop the last cell if the rest is closer to the length without it.
        if (steps.size() > 1 && sum - length > length - (sum - steps.back()))
        {
          sum -= steps.back();
          steps.pop_back();
        }
        for (double &s : steps)
          s *= length / sum;
        return steps;
      }

      /// The x of the middle of a sliding face (FaceSlip::sliding): where
      /// the lattice holds its face in x (loading::apply_fixed_grips(): the
      /// face nodes nearest W/2, the face's nodes being at multiples of the
      /// module h): W/2 if W/h is even, else W/2 - h/2 and W/2 + h/2.
      std::vector<double>
      middle_positions(const FarFieldSettings &prm)
      {
        const long n = std::lround(prm.width / prm.cell_size);
        if (n % 2 == 0)
          return {0.5 * prm.width};
        return {0.5 * (prm.width - prm.cell_size),
                0.5 * (prm.width + prm.cell_size)};
      }

      /// Whether face @p f (0: bottom, 1: top) is gripped and slides with
      /// its middle held (FaceSlip::sliding).
      bool
      pins_middle(const FarFieldSettings &prm, const unsigned int f)
      {
        const FaceLoad load = f == 0 ? prm.bottom : prm.top;
        const FaceSlip slip = f == 0 ? prm.bottom_slip : prm.top_slip;
        return load != FaceLoad::free && slip == FaceSlip::sliding;
      }

      unsigned int
      whole_multiple(const double length, const double unit, const char *what)
      {
        const long n = std::lround(length / unit);
        if (n < 1 || std::abs(n * unit - length) > 1e-9 * unit)
          throw std::invalid_argument(std::string("far field: ") + what
                                      + " must be a whole multiple of the cell "
                                        "size");
        return static_cast<unsigned int>(n);
      }
    } // namespace

    std::vector<double>
    graded_steps(const double y_bottom,
                 const double y_top,
                 const double fine_bottom,
                 const double fine_top,
                 const double cell_size,
                 const double growth,
                 const double max_size)
    {
      if (!(y_bottom <= fine_bottom && fine_bottom < fine_top
            && fine_top <= y_top))
        throw std::invalid_argument(
          "far field: the fine band must lie inside the box");
      const unsigned int n_fine
        = whole_multiple(fine_top - fine_bottom, cell_size, "the fine band");
      std::vector<double> below
        = growing_steps(fine_bottom - y_bottom, cell_size, growth, max_size);
      std::vector<double> steps(below.rbegin(), below.rend());
      steps.insert(steps.end(), n_fine, cell_size);
      const std::vector<double> above
        = growing_steps(y_top - fine_top, cell_size, growth, max_size);
      steps.insert(steps.end(), above.begin(), above.end());
      return steps;
    }

    template <>
    void
    ElasticFarField<3>::make_mesh()
    {
      const double       h   = prm.cell_size;
      const unsigned int n_x = whole_multiple(prm.width, h, "the width");
      const unsigned int n_z
        = whole_multiple(prm.thickness, h, "the thickness");
      const double max_size
        = prm.max_cell_size > 0 ? prm.max_cell_size : 8.0 * h;
      std::vector<std::vector<double>> steps(3);
      steps[0].assign(n_x, prm.width / n_x);
      steps[1] = graded_steps(prm.y_bottom,
                              prm.y_top,
                              prm.fine_bottom,
                              prm.fine_top,
                              h,
                              std::max(prm.growth, 1.0),
                              std::max(max_size, h));
      steps[2].assign(n_z, prm.thickness / n_z);
      // Colorized boundary ids: 0, 1 at x = 0, W; 2, 3 at y = y_b, y_t;
      // 4, 5 at z = 0, T.
      GridGenerator::subdivided_hyper_rectangle(
        triangulation,
        steps,
        Point<3>(0.0, prm.y_bottom, 0.0),
        Point<3>(prm.width, prm.y_top, prm.thickness),
        true);
    }

    template <>
    void
    ElasticFarField<2>::make_mesh()
    {
      const double       h   = prm.cell_size;
      const unsigned int n_x = whole_multiple(prm.width, h, "the width");
      const double       H   = prm.y_top - prm.y_bottom;
      const unsigned int n_H = whole_multiple(H, h, "the height");
      if (!(prm.y_bottom <= prm.fine_bottom && prm.fine_bottom < prm.fine_top
            && prm.fine_top <= prm.y_top))
        throw std::invalid_argument(
          "far field: the fine band must lie inside the box");
      const bool fine_at_top
        = prm.y_top - prm.fine_top < prm.fine_bottom - prm.y_bottom;
      if (std::min(prm.y_top - prm.fine_top, prm.fine_bottom - prm.y_bottom)
          > 1e-9 * h)
        throw std::invalid_argument(
          "far field: in 2D the fine band must touch the top or the bottom");
      const unsigned int n_fine
        = whole_multiple(prm.fine_top - prm.fine_bottom, h, "the fine band");
      // Coarse cells of 2^k h: the largest power of two not above the
      // largest cell size that divides the width and leaves the rows over
      // the fine band whole.
      const double max_size
        = prm.max_cell_size > 0 ? prm.max_cell_size : 8.0 * h;
      unsigned int k = 0;
      while ((2u << k) * h <= max_size * (1 + 1e-12) && n_x % (2u << k) == 0
             && ((n_fine + (2u << k) - 1) / (2u << k)) * (2u << k) <= n_H)
        ++k;
      const unsigned int c = 1u << k; // coarse cell size in units of h
      // Rows of c from the fine end; what is left (less than c) goes to
      // the last row (or is a row of its own if it is the only one).
      std::vector<double> rows;
      unsigned int        left = n_H;
      while (left >= c)
      {
        rows.push_back(c * h);
        left -= c;
      }
      if (left > 0)
      {
        if (rows.size() > (n_fine + c - 1) / c)
          rows.back() += left * h;
        else
          rows.push_back(left * h);
      }
      // rows are listed from the fine end; steps go from y_bottom up.
      std::vector<double> ordered = rows;
      if (fine_at_top)
        std::reverse(ordered.begin(), ordered.end());
      std::vector<std::vector<double>> steps(2);
      steps[0].assign(n_x / c, c * h);
      steps[1] = ordered;
      // Colorized boundary ids: 0, 1 at x = 0, W; 2, 3 at y = y_b, y_t.
      GridGenerator::subdivided_hyper_rectangle(triangulation,
                                                steps,
                                                Point<2>(0.0, prm.y_bottom),
                                                Point<2>(prm.width, prm.y_top),
                                                true);
      // Refine a cell of size s while its distance in y from the fine band
      // is below 2 s: cells of h over the band and two more h beyond it,
      // then each size over (at least) two cells.
      for (unsigned int level = 0; level < k; ++level)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
          {
            const double s    = cell->extent_in_direction(0);
            const double y_lo = cell->vertex(0)[1];
            const double y_hi = cell->vertex(3)[1];
            const double distance
              = std::max({0.0, prm.fine_bottom - y_hi, y_lo - prm.fine_top});
            if (s > 1.5 * h && distance < 2.0 * s - 1e-9 * h)
              cell->set_refine_flag();
          }
        triangulation.execute_coarsening_and_refinement();
      }
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned()
            && cell->vertex(3)[1] > prm.fine_bottom + 1e-9 * h
            && cell->vertex(0)[1] < prm.fine_top - 1e-9 * h
            && (std::abs(cell->extent_in_direction(0) - h) > 1e-9 * h
                || std::abs(cell->extent_in_direction(1) - h) > 1e-9 * h))
          throw std::logic_error("far field: a cell over the fine band is "
                                 "not of the cell size");
    }

    template <int dim>
    void
    ElasticFarField<dim>::constrain_face_middles()
    {
      const double                  tol = 1e-9 * prm.cell_size;
      std::vector<global_dof_index> indices(fe.n_dofs_per_cell());
      for (unsigned int f = 0; f < 2; ++f)
      {
        if (!pins_middle(prm, f))
          continue;
        const types::boundary_id id = f == 0 ? 2 : 3;
        for (const double x_m : middle_positions(prm))
          for (const auto &cell : dofs.active_cell_iterators())
            if (!cell->is_artificial())
              for (const unsigned int face : cell->face_indices())
                if (cell->face(face)->at_boundary()
                    && cell->face(face)->boundary_id() == id)
                {
                  double x_lo = cell->face(face)->vertex(0)[0], x_hi = x_lo;
                  for (const unsigned int v :
                       cell->face(face)->vertex_indices())
                  {
                    x_lo = std::min(x_lo, cell->face(face)->vertex(v)[0]);
                    x_hi = std::max(x_hi, cell->face(face)->vertex(v)[0]);
                  }
                  if (!(x_m > x_lo + tol && x_m < x_hi - tol))
                    continue;
                  // x_m inside this face: its x-DOFs on the face, by x.
                  cell->get_dof_indices(indices);
                  std::vector<std::pair<double, global_dof_index>> on_face;
                  for (unsigned int i = 0; i < indices.size(); ++i)
                    if (fe.system_to_component_index(i).first == 0
                        && fe.has_support_on_face(i, face))
                      on_face.emplace_back(map.transform_unit_to_real_cell(
                                             cell, fe.unit_support_point(i))[0],
                                           indices[i]);
                  std::sort(on_face.begin(), on_face.end());
                  bool is_node = false;
                  for (const auto &[x, g] : on_face)
                    is_node = is_node || std::abs(x - x_m) < tol;
                  if (is_node) // held by its DOF kind (set_dof_kinds())
                    continue;
                  // Only 2D Q1 gets here, with x_m the midpoint of the
                  // edge (FaceSlip::sliding); anything else is a bug.
                  if (on_face.size() != 2
                      || std::abs(on_face[0].first + on_face[1].first
                                  - 2.0 * x_m)
                           > tol)
                    throw std::logic_error(
                      "far field: the middle of a sliding face is neither a "
                      "node nor the midpoint of a face edge");
                  const global_dof_index a = on_face[0].second,
                                         b = on_face[1].second;
                  if (!constraints.is_constrained(b))
                  {
                    constraints.add_line(b);
                    constraints.add_entry(b, a, -1.0);
                  }
                }
      }
    }

    template <int dim>
    void
    ElasticFarField<dim>::set_dof_kinds()
    {
      const std::size_t n_local = locally_owned.n_elements();
      kinds.assign(n_local, DofKind::free);
      constrained.assign(n_local, false);
      for (std::size_t i = 0; i < n_local; ++i)
        constrained[i]
          = constraints.is_constrained(locally_owned.nth_index_in_set(i));
      // The DoFTools functions return locally relevant DOFs on several
      // ranks: mark the owned ones.
      auto mark = [&](const IndexSet &set, const DofKind kind)
      {
        for (const global_dof_index g : set)
          if (locally_owned.is_element(g))
            kinds[locally_owned.index_within_set(g)] = kind;
      };
      auto mask = [](const unsigned int component)
      {
        std::vector<bool> m(dim, false);
        m[component] = true;
        return ComponentMask(m);
      };

      if (dim == 3 && prm.plane_strain)
        mark(DoFTools::extract_dofs(dofs, mask(dim - 1)), DofKind::fixed);
      if (prm.lateral_rollers)
        mark(DoFTools::extract_boundary_dofs(dofs, mask(0), {0, 1}),
             DofKind::fixed);
      std::map<global_dof_index, Point<dim>> support;
      DoFTools::map_dofs_to_support_points(map, dofs, support);
      dof_points.assign(n_local, {{0.0, 0.0, 0.0}});
      for (std::size_t i = 0; i < n_local; ++i)
      {
        const Point<dim> &x = support.at(locally_owned.nth_index_in_set(i));
        for (unsigned int d = 0; d < dim; ++d)
          dof_points[i][d] = x[d];
      }
      for (unsigned int f = 0; f < 2; ++f)
      {
        const types::boundary_id id   = f == 0 ? 2 : 3;
        const FaceLoad           load = f == 0 ? prm.bottom : prm.top;
        const FaceSlip           slip = f == 0 ? prm.bottom_slip : prm.top_slip;
        for (unsigned int d = 0; d < 3; ++d)
        {
          face_dofs[f][d].clear();
          face_dof_keys[f][d].clear();
        }
        for (unsigned int d = 0; d < dim; ++d)
        {
          const IndexSet set
            = DoFTools::extract_boundary_dofs(dofs, mask(d), {id});
          for (const global_dof_index g : set)
            if (locally_owned.is_element(g))
            {
              const std::size_t i = locally_owned.index_within_set(g);
              if (!constrained[i])
              {
                const Point<dim> &x = support.at(g);
                face_dofs[f][d].push_back(i);
                face_dof_keys[f][d].push_back({{x[0], x[dim - 1]}});
              }
            }
          if (load == FaceLoad::free)
            continue;
          const bool hinged = f == 0 ? prm.bottom_hinged : prm.top_hinged;
          if (d == 1)
            mark(set,
                 load == FaceLoad::driven || hinged ? DofKind::driven
                                                    : DofKind::fixed);
          else if (d != 0 || slip == FaceSlip::clamped)
            mark(set, DofKind::fixed);
          else if (slip == FaceSlip::sliding)
          {
            // x held at the middle only where it is a node (else it is
            // the constraint of constrain_face_middles()).
            const std::vector<double> middle = middle_positions(prm);
            for (const global_dof_index g : set)
              if (locally_owned.is_element(g))
              {
                const std::size_t i = locally_owned.index_within_set(g);
                for (const double x_m : middle)
                  if (std::abs(dof_points[i][0] - x_m) < 1e-9 * prm.cell_size)
                    kinds[i] = DofKind::fixed;
              }
          }
        }
      }
      // Hanging nodes follow their parents: never moved by the step.
      for (std::size_t i = 0; i < n_local; ++i)
        if (constrained[i])
          kinds[i] = DofKind::fixed;

      // Every owned DOF lies on a locally owned or a ghost cell.
      components.assign(n_local, 0);
      std::vector<global_dof_index> indices(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            if (locally_owned.is_element(indices[i]))
              components[locally_owned.index_within_set(indices[i])]
                = fe.system_to_component_index(i).first;
        }
    }

    template void ElasticFarField<2>::constrain_face_middles();
    template void ElasticFarField<3>::constrain_face_middles();
    template void ElasticFarField<2>::set_dof_kinds();
    template void ElasticFarField<3>::set_dof_kinds();
  } // namespace fe
} // namespace ldemfem
