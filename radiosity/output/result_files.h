#pragma once
// The solver's results as files for other tools: the per-element CSV and the convergence log.
// Both are built as text, for the caller to write (OutputFiles writes a bake's outputs together).

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

// Header: id,cx,cy,cz,nx,ny,nz,area,rho_r,rho_g,rho_b,emit_r,emit_g,emit_b,b_r,b_g,b_b,
// unshot_r,unshot_g,unshot_b, a row per side (element_mesh.h: the elements' fronts, then the
// backs of two-sided ones, with the normal they face along). `radiosity` is the accumulated B
// without the ambient term.
std::string elements_csv(const ElementMesh& mesh, const std::vector<glm::dvec3>& radiosity,
                         const std::vector<glm::dvec3>& unshot);

// Rows of shot,seconds,shooter,unshot_fraction,hemicubes.
class ConvergenceLog {
 public:
  static constexpr const char* kHeader = "shot,seconds,shooter,unshot_fraction,hemicubes";
  void add(std::uint64_t shot, double seconds, std::int64_t shooter, double unshot_fraction,
           std::uint64_t hemicubes);
  std::uint64_t last_shot() const { return last_shot_; }
  bool empty() const { return text_.empty(); }
  // The header line and the rows.
  std::string text() const;

 private:
  std::string text_;
  std::uint64_t last_shot_ = 0;
};

}  // namespace rad
