// Extension of the face velocity over neighbouring faces (velocity_extension.hpp).
#include "mlsls/flow/velocity_extension.hpp"

#include <petscdmda.h>

#include <algorithm>
#include <cmath>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/dmda_arrays.hpp"

namespace mlsls {

void extend_face_velocity(const Grid& grid, int layers, Extrapolation extrapolation, Vec known,
                          Vec face_velocity) {
  const int dim = grid.dim();
  DM dm = grid.face_dm();
  const ArrayBox owned = owned_box(dm, dim), ghosted = ghosted_box(dm, dim);
  auto inside = [&](const PetscInt(&q)[3], int d) {
    return q[d] >= ghosted.start[d] && q[d] < ghosted.start[d] + ghosted.size[d];
  };
  for (int layer = 0; layer < layers; ++layer) {
    // Ghosts beyond the walls read unknown (0).
    const LocalCopy was_known(dm, known, 0.0), was(dm, face_velocity, 0.0);
    PetscScalar *is_known = nullptr, *u = nullptr;
    MLSLS_CALL(VecGetArray(known, &is_known));
    MLSLS_CALL(VecGetArray(face_velocity, &u));
    PetscInt p[3];
    for (p[2] = owned.start[2]; p[2] < owned.start[2] + owned.size[2]; ++p[2])
      for (p[1] = owned.start[1]; p[1] < owned.start[1] + owned.size[1]; ++p[1])
        for (p[0] = owned.start[0]; p[0] < owned.start[0] + owned.size[0]; ++p[0])
          for (int c = 0; c < dim; ++c) {
            const PetscInt n = dim * owned.index(p) + c;
            if (PetscRealPart(is_known[n]) > 0.5) continue;
            bool outside = false;  // a point past the last cell in another axis: no face
            for (int e = 0; e < dim; ++e) outside |= e != c && p[e] == grid.cells()[e];
            if (outside) continue;
            if (p[c] == 0 || p[c] == grid.cells()[c]) continue;  // a wall keeps its condition
            double sum = 0.0;
            int count = 0;
            for (int d = 0; d < dim; ++d)
              for (int side = -1; side <= 1; side += 2) {
                PetscInt q[3] = {p[0], p[1], p[2]};
                q[d] += side;
                if (!inside(q, d)) continue;
                const PetscInt m = dim * ghosted.index(q) + c;
                if (PetscRealPart(was_known.values()[m]) < 0.5) continue;
                double value = PetscRealPart(was.values()[m]);
                q[d] += side;
                if (extrapolation == Extrapolation::linear && inside(q, d)) {
                  const PetscInt beyond = dim * ghosted.index(q) + c;
                  if (PetscRealPart(was_known.values()[beyond]) > 0.5)
                    value = 2.0 * value - PetscRealPart(was.values()[beyond]);
                }
                sum += value;
                ++count;
              }
            if (count > 0) u[n] = sum / count, is_known[n] = 1.0;
          }
    MLSLS_CALL(VecRestoreArray(face_velocity, &u));
    MLSLS_CALL(VecRestoreArray(known, &is_known));
  }
}

void add_normal_part_of_extension(const Grid& grid, const RegionTable& regions, Vec phi, Vec chi,
                                  Vec extended, Vec face_velocity) {
  const int dim = grid.dim();
  DM faces = grid.face_dm(), cells = grid.cell_dm();
  Vec change = nullptr;  // Delta = extended - face_velocity, ghosted below
  MLSLS_CALL(DMGetGlobalVector(faces, &change));
  MLSLS_CALL(VecWAXPY(change, -1.0, face_velocity, extended));
  const LocalCopy delta_of(faces, change, 0.0);
  MLSLS_CALL(DMRestoreGlobalVector(faces, &change));
  const LocalCopy local_phi(cells, phi, 0.0), local_chi(cells, chi, -1.0);
  const ArrayBox owned = owned_box(faces, dim), face_box = ghosted_box(faces, dim),
                 cell_box = ghosted_box(cells, dim);
  // The signed distance at cell q clamped to the domain (within the ghosts of any owned
  // face's neighbours), < 0 in the liquid.
  auto signed_distance = [&](PetscInt(&q)[3]) {
    for (int d = 0; d < dim; ++d) q[d] = std::clamp<PetscInt>(q[d], 0, grid.cells()[d] - 1);
    const PetscInt cell = cell_box.index(q);
    const double value = PetscRealPart(local_phi.values()[cell]);
    const long region = std::lround(PetscRealPart(local_chi.values()[cell]));
    return has_phase(regions, region, Phase::liquid) ? value : -value;
  };
  // Delta of component c at face point q (0 where the extension left the face).
  auto delta_at = [&](int c, const PetscInt(&q)[3]) {
    return PetscRealPart(delta_of.values()[dim * face_box.index(q) + c]);
  };
  PetscScalar* u = nullptr;
  MLSLS_CALL(VecGetArray(face_velocity, &u));
  PetscInt q[3];
  for (q[2] = owned.start[2]; q[2] < owned.start[2] + owned.size[2]; ++q[2])
    for (q[1] = owned.start[1]; q[1] < owned.start[1] + owned.size[1]; ++q[1])
      for (q[0] = owned.start[0]; q[0] < owned.start[0] + owned.size[0]; ++q[0])
        for (int c = 0; c < dim; ++c) {
          double delta[3] = {0, 0, 0};
          delta[c] = delta_at(c, q);
          if (delta[c] == 0.0) continue;
          const PetscInt lower[3] = {q[0] - (c == 0), q[1] - (c == 1), q[2] - (c == 2)};
          const PetscInt* const cells_of_face[2] = {q, lower};
          double n[3] = {0, 0, 0};
          {
            PetscInt a[3] = {q[0], q[1], q[2]}, b[3] = {lower[0], lower[1], lower[2]};
            n[c] = signed_distance(a) - signed_distance(b);
          }
          for (int d = 0; d < dim; ++d) {
            if (d == c) continue;
            double sum = 0.0;  // Delta_d: the mean over the changed d-faces of the two cells
            int count = 0;
            for (const PetscInt* cell : cells_of_face) {
              // n_d: central difference over the cells on either side, one-sided at a wall.
              PetscInt plus[3] = {cell[0], cell[1], cell[2]},
                       minus[3] = {cell[0], cell[1], cell[2]};
              plus[d] = std::min<PetscInt>(plus[d] + 1, grid.cells()[d] - 1);
              minus[d] = std::max<PetscInt>(minus[d] - 1, 0);
              const PetscInt span = plus[d] - minus[d];
              if (span > 0) n[d] += 0.5 * (signed_distance(plus) - signed_distance(minus)) / span;
              for (int up = 0; up <= 1; ++up) {
                PetscInt r[3] = {cell[0], cell[1], cell[2]};
                r[d] += up;
                const double value = delta_at(d, r);
                if (value != 0.0) sum += value, ++count;
              }
            }
            if (count > 0) delta[d] = sum / count;
          }
          double length = 0.0, along = 0.0;
          for (int d = 0; d < dim; ++d) length += n[d] * n[d], along += delta[d] * n[d];
          if (length > 0.0) u[dim * owned.index(q) + c] += along * n[c] / length;
        }
  MLSLS_CALL(VecRestoreArray(face_velocity, &u));
}

void mark_faces_of_class(Vec face_class, int c, Vec known) {
  PetscInt n = 0;
  MLSLS_CALL(VecGetLocalSize(known, &n));
  const PetscScalar* k = nullptr;
  PetscScalar* mark = nullptr;
  MLSLS_CALL(VecGetArrayRead(face_class, &k));
  MLSLS_CALL(VecGetArray(known, &mark));
  for (PetscInt f = 0; f < n; ++f) mark[f] = std::lround(PetscRealPart(k[f])) == c ? 1.0 : 0.0;
  MLSLS_CALL(VecRestoreArray(known, &mark));
  MLSLS_CALL(VecRestoreArrayRead(face_class, &k));
}

void start_taken_faces_from_their_class(const Grid& grid, Vec class_before, Vec class_now, int c,
                                        Vec face_velocity) {
  DM dm = grid.face_dm();
  Vec known = nullptr, extended = nullptr;
  MLSLS_CALL(DMGetGlobalVector(dm, &known));
  MLSLS_CALL(DMGetGlobalVector(dm, &extended));
  mark_faces_of_class(class_before, c, known);
  MLSLS_CALL(VecCopy(face_velocity, extended));
  extend_face_velocity(grid, 1, Extrapolation::constant, known, extended);
  PetscInt n = 0;
  MLSLS_CALL(VecGetLocalSize(face_velocity, &n));
  const PetscScalar *now = nullptr, *value = nullptr;
  PetscScalar* u = nullptr;
  MLSLS_CALL(VecGetArrayRead(class_now, &now));
  MLSLS_CALL(VecGetArrayRead(extended, &value));
  MLSLS_CALL(VecGetArray(face_velocity, &u));
  for (PetscInt f = 0; f < n; ++f)
    if (std::lround(PetscRealPart(now[f])) == c) u[f] = value[f];  // unchanged where it was c
  MLSLS_CALL(VecRestoreArray(face_velocity, &u));
  MLSLS_CALL(VecRestoreArrayRead(extended, &value));
  MLSLS_CALL(VecRestoreArrayRead(class_now, &now));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &extended));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &known));
}

}  // namespace mlsls
