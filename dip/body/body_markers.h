#pragma once
// The 67 surface markers of the paper's body representation and the foot contact
// vertices, found on the mannequin mesh by rules relative to the rest skeleton.
//
// The marker set follows SSM2 (the 67-marker placement of Zhang et al. 2021, "We are
// more than our joints", used by DIMOS), with its names, made left/right symmetric:
// 5 midline markers and 31 pairs "L<name>"/"R<name>". SSM2's two unpaired right-side
// markers (RBUSTLO, RFRM2IN) are replaced by the mirrors of its unpaired left-side ones
// (RBUST, RIWR). Names (L/R prefix dropped for pairs):
//   head   FHD front head (temple), BHD back head, CHEECK cheek (SSM2's spelling)
//   trunk  C7 7th cervical vertebra, CLAV jugular notch, STRN sternum (xiphoid),
//          T8 8th thoracic vertebra, MBLLY navel, BUST chest, BAK back (lower
//          scapula), NWST side of the waist, FWT front waist (ASIS), BWT back waist
//          (PSIS), BUM buttock
//   arm    SHO acromion, BSH back of the shoulder, BCEP biceps, ELB lateral elbow,
//          ELBIN medial elbow, FRM2 forearm, IWR radial (thumb-side) wrist, OWR ulnar
//          wrist, FIN middle finger knuckle, THMB thumb
//   leg    THI lateral thigh, FTHI front thigh, FTHIIN inner front thigh, KNE lateral
//          knee, KNI medial knee, TIB shin, ANK lateral malleolus, HEE heel, RSTBEEF
//          instep (top of the midfoot), MT1 1st metatarsal head (inner ball), MT5 5th
//          metatarsal (outer edge of the foot), TOE top of the toes
// Rule: from an anchor point inside the body (joints plus an offset) a ray is cast in a
// given direction; the marker is the mesh vertex nearest to where the ray first leaves
// the surface.
#include <array>
#include <string>
#include <vector>

#include "dip/body/mannequin_mesh.h"

namespace dip {

constexpr int kNumMarkers = 67;

struct BodyMarker {
  std::string name;
  int vertex = -1;
};

// The markers in a fixed order (midline first, then the pairs, left before right).
// Throws std::runtime_error if a rule finds no surface (a mesh that is not the
// mannequin's).
std::vector<BodyMarker> MannequinMarkers(const MannequinMesh& mesh);

// For each marker of MannequinMarkers(), the index of its mirror marker.
std::vector<int> MarkerMirror(const std::vector<BodyMarker>& markers);

// Foot contact vertices, for contact and foot-skating rewards: the sole vertices (within
// 1.5 cm of the floor height) of each foot, split by the nearest of three sole points:
// heel (under the heel, 3.5 cm behind the ankle), ball (under the foot joint) and toe
// (5 cm in front of the foot joint). Each group holds several vertices, sorted.
struct FootContacts {
  std::vector<int> heel, ball, toe;
};
// [0] = left foot, [1] = right foot.
std::array<FootContacts, 2> FootContactVertices(const MannequinMesh& mesh);

// Vertex -> its mirror vertex (x negated). Uses mesh.mirror when present, else matches
// positions; throws std::runtime_error if the mesh is not mirror-symmetric.
std::vector<int> MirrorVertexMap(const MannequinMesh& mesh);

}  // namespace dip
