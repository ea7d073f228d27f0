#include "radiosity/output/result_files.h"

#include <cstdio>
#include <string>

namespace rad {
namespace {

// %.9g keeps double values readable and round-trips float precision; radiosity needs no more.
void append_values(std::string& out, std::initializer_list<double> values) {
  char buffer[32];
  for (double value : values) {
    const int length = std::snprintf(buffer, sizeof buffer, ",%.9g", value);
    out.append(buffer, static_cast<std::size_t>(length));
  }
}

void append_vector(std::string& out, glm::dvec3 v) {
  append_values(out, {v.x, v.y, v.z});
}

}  // namespace

std::string elements_csv(const ElementMesh& mesh, const std::vector<glm::dvec3>& radiosity,
                         const std::vector<glm::dvec3>& unshot) {
  std::string out =
      "id,cx,cy,cz,nx,ny,nz,area,rho_r,rho_g,rho_b,emit_r,emit_g,emit_b,b_r,b_g,b_b,"
      "unshot_r,unshot_g,unshot_b\n";
  out.reserve(out.size() + radiosity.size() * 200);
  for (std::size_t s = 0; s < radiosity.size(); ++s) {
    const std::uint32_t e = mesh.side_element(s);
    out += std::to_string(s);
    append_vector(out, mesh.centroid[e]);
    append_vector(out, mesh.side_normal(s));
    append_values(out, {mesh.area[e]});
    append_vector(out, mesh.reflectance[e]);
    append_vector(out, mesh.emission[e]);
    append_vector(out, radiosity[s]);
    append_vector(out, unshot[s]);
    out += '\n';
  }
  return out;
}

void ConvergenceLog::add(std::uint64_t shot, double seconds, std::int64_t shooter,
                         double unshot_fraction, std::uint64_t hemicubes) {
  char line[160];
  std::snprintf(line, sizeof line, "%llu,%.6f,%lld,%.9g,%llu\n",
                static_cast<unsigned long long>(shot), seconds, static_cast<long long>(shooter),
                unshot_fraction, static_cast<unsigned long long>(hemicubes));
  text_ += line;
  last_shot_ = shot;
}

std::string ConvergenceLog::text() const {
  return std::string(kHeader) + "\n" + text_;
}

}  // namespace rad
