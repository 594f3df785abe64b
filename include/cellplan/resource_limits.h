// The resource policy: how large an input may be, so that a small file can never make
// cellplan hang, exhaust memory or write without bound. Exceeding a cap is bad input
// (exit 2) naming the field and the cap. README.md ("Resource limits") lists them.
#pragma once

#include <cstddef>
#include <string>

namespace cellplan {

constexpr std::size_t kMaxCellFileBytes = 10u << 20;   ///< a cell file, 10 MiB
constexpr std::size_t kMaxUrdfBytes = 50u << 20;       ///< a URDF, 50 MiB
constexpr std::size_t kMaxMeshBytes = 200u << 20;      ///< a mesh file, 200 MiB
constexpr std::size_t kMaxMeshTriangles = 200000;      ///< per mesh
constexpr int kMaxXmlDepth = 64;                       ///< nesting of URDF elements
constexpr int kMaxSupportPoints = 10000;               ///< given in a task
constexpr int kMaxFreeAxisAngles = 3600;               ///< samples of a free tool axis
constexpr long long kMaxOutputSamples = 1000000;       ///< rows of trajectory.csv
constexpr double kMaxCoordinate = 100.0;               ///< m, |x| of any position in a cell
constexpr double kMaxLinkMass = 1e5;                    ///< kg, a link's mass
constexpr double kMaxLinkInertia = 1e5;                 ///< kg·m², an entry of a link's inertia tensor
constexpr double kMaxExtent = 100.0;                   ///< m, a size, distance or length
constexpr double kMinExtent = 1e-6;                    ///< m, the smallest size of a shape
constexpr double kMaxMass = 1e4;                       ///< kg, a tool or a carried part
constexpr double kMaxInertia = 1e4;                    ///< kg·m², an entry of an inertia tensor
constexpr double kMaxAngle = 1000.0;                   ///< rad, |angle| in a pose or task point
constexpr int kMaxTurnCopies = 4096;                   ///< 2π copies of a configuration the joint ranges hold
constexpr double kMaxGraphEdges = 2e8;                 ///< edges of Γ_L (the 900-point seam has 8.1e7)
constexpr int kMaxProposalEnds = 64;                   ///< start and goal configurations of one proposal

/// The whole of a regular file of at most `cap` bytes (no devices, FIFOs or folders,
/// which could block or never end). Throws InputError naming `where` (the file that
/// references it, or the file itself), `line` and `field`.
std::string read_input_file(const std::string& path, std::size_t cap, const std::string& what,
                            const std::string& where = "", int line = 0, const std::string& field = "");

/// The same checks without reading (for files another library reads).
void check_input_file(const std::string& path, std::size_t cap, const std::string& what,
                      const std::string& where = "", int line = 0, const std::string& field = "");

}  // namespace cellplan
