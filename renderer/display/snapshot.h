#pragma once
// One picture of a mesh from a view, rendered off-screen (4x multisampled) and read back. The
// bake CLI and the snapshot tests use it; the context must be current.

#include "radiosity/output/png_io.h"
#include "radiosity/scene/view.h"
#include "renderer/display/display_pass.h"
#include "renderer/display/gpu_mesh.h"

namespace rad::gl {

Image render_snapshot(const DisplayPass& pass, const GpuMesh& mesh, const View& view,
                      const DisplaySettings& settings, int width, int height);

}  // namespace rad::gl
