#pragma once
// Procedural building scenes: simple solids of chosen size and shape (rectilinear blocks, a
// pitched roof, a round tower, a deck over a passage), to check that the planner does not depend
// on the size and shape of the bundled scenes.
//
// Every scene is one closed, 2-manifold, outward-oriented surface (each edge shared by exactly two
// triangles that traverse it in opposite directions), floor included, standing on z = 0 and
// centred on x = y = 0, in metres, z up: the frame of the bundled scenes.

#include <string>
#include <vector>

#include "core/mesh.h"

namespace vantage::scenegen {

// The building. Fields a shape does not use are ignored (neither validated nor read).
struct SceneSpec {
  std::string shape = "box";   // one of knownShapes()
  double length_m = 40;        // footprint extent along x
  double width_m = 30;         // footprint extent along y
  double height_m = 12;        // roof height above the ground; for "tower", the podium's roof
  double wing_m = 10;          // wall-to-wall thickness of a wing (l_shape, courtyard, u_shape);
                               // for "tower", the side of the tower's square footprint
  double tower_height_m = 40;  // "tower" only: height of the tower's top above the ground
  double ridge_height_m = 18;  // "gable" only: height of the roof's ridge above the ground
  double passage_height_m = 6;  // "bridge" only: clear height of the passage under the deck

  // ConfigError "scene.<field> = <value>: <rule>" for an unknown shape (naming the known ones),
  // a size that is not finite and > 0, a wing too thick for the footprint, a tower or a ridge
  // not above the roof, a passage not below it.
  void validate() const;
};

// The shape names, in the order the help lists them:
//   box        a cuboid length x width x height
//   l_shape    two wings of thickness wing along the -y and -x sides of the footprint
//   courtyard  a rectangular ring of thickness wing around a courtyard open to the sky
//   u_shape    a wing along the -y side and two along the -x and +x sides, open towards +y
//   tower      a podium length x width x height, with a wing x wing tower up to tower_height,
//              centred on it
//   gable      a block length x width x height under a pitched roof, its ridge along x at
//              ridge_height (slanted faces)
//   cylinder   a round tower: an elliptical prism, axes length and width, height high, as a
//              regular 48-sided polygon (faces at every angle about z)
//   bridge     a deck over a passage: two piers of thickness wing at the x ends, joined above
//              passage_height by a deck up to height (an underside, a passage through)
const std::vector<std::string>& knownShapes();

// The scene's surface (see the top of this file). Validates `spec` first (ConfigError).
TriangleMesh makeScene(const SceneSpec& spec);

// The volume a closed mesh encloses (m^3), by the divergence theorem, summed in double over the
// float vertices: positive when the triangles face outwards. Meaningless for an open mesh.
double enclosedVolumeM3(const TriangleMesh& mesh);

// The volume of the solid `spec` describes (m^3), from the shape's formula. Validates `spec`
// first (ConfigError).
double analyticVolumeM3(const SceneSpec& spec);

}  // namespace vantage::scenegen
