#include "radiosity/solve/direct_solver.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "radiosity/common/atomic_file.h"

namespace rad {
namespace {

constexpr char kMagic[8] = {'R', 'A', 'D', 'F', 'F', 'M', '0', '1'};

template <typename T>
void append(std::string& bytes, const T* data, std::size_t count) {
  bytes.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

template <typename T>
bool read(std::ifstream& file, T* data, std::size_t count) {
  return static_cast<bool>(
      file.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(count * sizeof(T))));
}

// E + rho * (F B) for one element, F B gathered from the current B.
glm::dvec3 gathered(const ElementMesh& mesh, const FormFactorRow& row,
                    const std::vector<glm::dvec3>& radiosity, std::size_t i) {
  glm::dvec3 incoming{0.0};
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    incoming += row.factor(k) * radiosity[row.receivers[k]];
  }
  return mesh.emission[i] + mesh.reflectance[i] * incoming;
}

}  // namespace

std::size_t FormFactorMatrix::nonzeros() const {
  std::size_t total = 0;
  for (const FormFactorRow& row : rows) total += row.receivers.size();
  return total;
}

FormFactorMatrix compute_form_factor_matrix(
    const ElementMesh& mesh, FormFactorSource& source,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::size_t count = mesh.patch_count();
  FormFactorMatrix matrix;
  matrix.rows.resize(count);
  const std::size_t batch = std::max<std::size_t>(1, source.traits().preferred_batch);
  std::vector<std::uint32_t> shooters;
  for (std::size_t first = 0; first < count; first += batch) {
    const std::size_t size = std::min(batch, count - first);
    shooters.clear();
    for (std::size_t k = 0; k < size; ++k)
      shooters.push_back(static_cast<std::uint32_t>(first + k));
    source.compute_rows(shooters, std::span(matrix.rows).subspan(first, size));
    if (progress) progress(first + size, count);
  }
  return matrix;
}

void save_form_factor_matrix(const std::filesystem::path& path, std::uint64_t key,
                             const FormFactorMatrix& matrix) {
  std::string bytes;
  append(bytes, kMagic, sizeof kMagic);
  append(bytes, &key, 1);
  const std::uint64_t count = matrix.rows.size();
  append(bytes, &count, 1);
  for (const FormFactorRow& row : matrix.rows) {
    const std::uint64_t size = row.receivers.size();
    append(bytes, &size, 1);
    append(bytes, row.receivers.data(), row.receivers.size());
    append(bytes, row.factors.data(), row.factors.size());
  }
  write_file_atomic(path, bytes);
}

bool load_form_factor_matrix(const std::filesystem::path& path, std::uint64_t key,
                             std::size_t element_count, FormFactorMatrix& matrix) {
  std::ifstream file(path, std::ios::binary);
  char magic[sizeof kMagic];
  std::uint64_t stored_key = 0, count = 0;
  if (!read(file, magic, sizeof magic) || !std::equal(magic, magic + sizeof magic, kMagic) ||
      !read(file, &stored_key, 1) || stored_key != key || !read(file, &count, 1) ||
      count != element_count) {
    return false;
  }
  FormFactorMatrix loaded;
  loaded.rows.resize(count);
  for (FormFactorRow& row : loaded.rows) {
    std::uint64_t size = 0;
    if (!read(file, &size, 1) || size > element_count) return false;
    row.receivers.resize(size);
    row.factors.resize(size);
    if (!read(file, row.receivers.data(), size) || !read(file, row.factors.data(), size)) {
      return false;
    }
    for (std::uint32_t receiver : row.receivers) {
      if (receiver >= element_count) return false;
    }
  }
  matrix = std::move(loaded);
  return true;
}

DirectSolution solve_direct(const ElementMesh& mesh, const FormFactorMatrix& matrix,
                            double tolerance, int max_sweeps) {
  const std::size_t count = mesh.element_count();
  if (matrix.rows.size() != count || mesh.two_sided() || !mesh.transmittance.empty()) {
    throw std::invalid_argument(
        "solve_direct: needs one row per element (a single-level mesh of one-sided, opaque "
        "elements, every element a patch)");
  }
  DirectSolution solution;
  solution.radiosity = mesh.emission;
  auto& b = solution.radiosity;
  for (solution.sweeps = 0; solution.sweeps < max_sweeps; ++solution.sweeps) {
    double change = 0.0, largest = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 next = gathered(mesh, matrix.rows[i], b, i);
      const glm::dvec3 step = glm::abs(next - b[i]);
      change = std::max({change, step.x, step.y, step.z});
      b[i] = next;
      largest = std::max({largest, next.x, next.y, next.z});
    }
    // A Gauss-Seidel step bounds the residual of the previous iterate; check the real one
    // only when the steps say it could be small enough.
    if (largest == 0.0 || change <= tolerance * largest) {
      double residual = 0.0;
      for (std::size_t i = 0; i < count; ++i) {
        const glm::dvec3 r = glm::abs(gathered(mesh, matrix.rows[i], b, i) - b[i]);
        residual = std::max({residual, r.x, r.y, r.z});
      }
      solution.residual = largest > 0.0 ? residual / largest : 0.0;
      if (solution.residual <= tolerance) break;
    }
  }
  return solution;
}

}  // namespace rad
