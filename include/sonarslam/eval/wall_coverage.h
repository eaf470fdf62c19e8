#pragma once
/// Which wall stretches the robot drove along became line landmarks (issue 8's goal: "every
/// corridor wall stretch of 3 m or more that the robot drives along is a line landmark").
///
/// Plain types only: the caller converts its world (the simulator's faces) and its map (the
/// EKF's line landmarks) into them. Everything is in the TRUE world frame. The map frame of
/// sonarslam starts at the first odometry pose, and a simulated log's odometry starts at the true
/// start pose, so for simulated logs the map frame is the world frame; for other logs the caller
/// must move the map lines into the world frame first (`sonarslam slam` anchors the first odometry
/// pose onto the first true pose, which is the identity on simulated logs).
///
/// Definitions (the defaults are in WallCoverageOptions):
///
/// - A point q of a true face is *driven along* when the robot's true path, taken as the polyline
///   through its poses, passes abreast of q: some path segment between two consecutive poses
///   k, k+1 covers q's position along the face (q's parameter along the face lies between the
///   projections of the two poses onto the face's line), and both poses
///     * lie on the face's reflecting side (signed distance > 0, the left of from -> to),
///     * at a perpendicular distance of at most `maxDistance` from the face's line,
///     * with a heading within `maxHeadingDeg` of parallel to the face (either direction; both
///       poses in the same direction, so a reversal in place does not count).
///   So the driven-along set of a face is the union, over such pose pairs, of the intervals
///   [s_k, s_k+1] (the poses' projections along the face), clipped to the face.
/// - A *stretch* is a maximal connected part of that set of length >= `minLength`.
/// - A stretch is *mapped* when some map line
///     * has its normal within `angleGateDeg` of the face's normal, modulo the normal's sign,
///     * passes within `offsetGate` of the stretch's midpoint (perpendicular distance), and
///     * has a seen extent whose projection onto the face's direction overlaps at least
///       `minOverlapFraction` of the stretch's length.
///   Among the lines passing both gates the one with the largest overlap is reported (also for
///   an unmapped stretch, to tell "a line, too short" from "no line").
///
/// Not modelled: occlusion (a face hidden behind another one within `maxDistance` still counts)
/// and the sonar's range; a robot abreast of a face 2 m away is taken to be driving along it.

#include <sonarslam/core/pose.h>

#include <cstddef>
#include <vector>

namespace sonarslam::eval
{
/// One reflecting plane face of the true world: it reflects on its left when walking from
/// `from` to `to` (the simulator's sim::Wall convention).
struct TrueFace
{
  Point2 from, to;
};

/// One line landmark in the true world frame: the line x cos(alpha) + y sin(alpha) = rho and the
/// part of it the robot has seen (extentFrom..extentTo, points on or near the line). A line
/// without a seen extent should be given a zero-length extent: it overlaps nothing.
struct MapLine
{
  double rho = 0, alpha = 0;
  Point2 extentFrom, extentTo;
  int id = -1;  ///< The caller's landmark id, copied into the result.
};

struct WallCoverageOptions
{
  double minLength = 3.0;           ///< m: shorter driven-along parts are not stretches
  double maxDistance = 2.0;         ///< m: perpendicular distance of the robot from the face
  double maxHeadingDeg = 20.0;      ///< robot heading from parallel to the face, either direction
  double angleGateDeg = 5.0;        ///< map line normal against the face normal, modulo sign
  double offsetGate = 0.15;         ///< m: map line from the stretch's midpoint
  double minOverlapFraction = 0.5;  ///< of the stretch's length, by the map line's seen extent
};

struct WallStretch
{
  std::size_t face = 0;    ///< Index into the faces given.
  Point2 from, to;         ///< On the face, in the face's from -> to direction.
  double length = 0;       ///< m
  bool mapped = false;
  /// The best map line passing both gates (largest overlap): index into the map lines given, or
  /// -1 when no line passes the gates; mapLineId is that line's MapLine::id.
  int mapLine = -1;
  int mapLineId = -1;
  double overlapFraction = 0;  ///< of the best gated line (0 when none)
};

struct WallCoverage
{
  std::vector<WallStretch> stretches;  ///< By face index, then along the face.
  std::size_t mapped = 0;
  double mappedFraction = 0;  ///< mapped / stretches; 0 when there is no stretch
  double length = 0;          ///< m, all stretches
  double mappedLength = 0;    ///< m, mapped stretches
};

/// The stretches of `faces` driven along by `truePath` and which of them `mapLines` cover (see
/// the definitions above). Throws std::invalid_argument for non-positive or non-finite options.
WallCoverage wallCoverage(const std::vector<TrueFace>& faces, const std::vector<Pose2>& truePath,
                          const std::vector<MapLine>& mapLines, const WallCoverageOptions& options = {});

/// One range reading that updated line landmark `landmarkId` in the EKF (a readings.csv row,
/// after the merges), its transducer placed at the TRUE pose of its step.
struct TrueFrameReading
{
  int landmarkId = -1;
  Point2 transducer;  ///< Position, true world frame.
  double axis = 0;    ///< Beam axis (rad), true world frame.
  double range = 0;   ///< m, as measured.
  double sigma = 0;   ///< m, the range's standard deviation in the update (readings.csv's).
};

/// Gates of wallCoverageByReadings: the stretches are WallCoverageOptions' (minLength,
/// maxDistance, maxHeadingDeg; its minOverlapFraction is the coverage asked for; its line gates
/// are not used).
struct ReadingCoverageOptions
{
  WallCoverageOptions stretches;
  /// A wall is heard specularly when its normal through the transducer lies within this of the
  /// beam's axis: [line_detector] wall_lobe_deg's default (the simulator's wall lobe).
  double wallLobeDeg = 27.5;
  /// A reading is an echo of a face when its range is within this many of its own standard
  /// deviations of the perpendicular distance: 2.5758, the two-sided 99 % normal quantile, the
  /// filter's own 1-dof gate (reading_chi2_probability = 0.99).
  double rangeGateSigmas = 2.5758293035489;
};

/// Issue 8's goal read as its words say, "every stretch is a line landmark", and measured
/// against the truth instead of in a map frame: a stretch is *mapped* when one line landmark's
/// own readings, each placed at the true pose of its step, are echoes of the stretch's face whose
/// feet span at least `stretches.minOverlapFraction` of the stretch. A reading is an echo of the
/// face (the first one: nearest in range) when the transducer is on the face's reflecting
/// side, the foot of its perpendicular lies on the face, the face's normal lies within
/// `wallLobeDeg` of the beam's axis and the range is within `rangeGateSigmas` sigma of the
/// perpendicular distance. The map's frame (and so the pose error at the time the wall was
/// mapped, which wallCoverage's offset gate counts against it) plays no part: this asks which
/// wall each landmark is, the ATE how well it is placed. In the result mapLine is -1,
/// mapLineId the best landmark's id (-1 when no landmark heard the stretch) and overlapFraction
/// the span of its feet. Throws std::invalid_argument for non-positive or non-finite options.
WallCoverage wallCoverageByReadings(const std::vector<TrueFace>& faces, const std::vector<Pose2>& truePath,
                                    const std::vector<TrueFrameReading>& readings,
                                    const ReadingCoverageOptions& options = {});

/// How far the map lines' seen extents agree with the true faces (issue 12 item 6: an extent
/// should reach only as far as the wall was observed). A point of a map line's extent is *on a
/// face* when some true face runs within `angleGateDeg` of the line (modulo the normal's sign),
/// the point projects onto the face between its ends and lies within `offsetGate` of the
/// face's line. Every map line
/// counts, with its extent in the true world frame.
struct LineExtentAgreement
{
  std::size_t lines = 0;
  double extentLength = 0;  ///< m: the map lines' extents, summed
  double offFaces = 0;      ///< m: the parts of those extents on no true face, summed
  /// The faces a map line's on-face part overlaps by at least `minFaceOverlap` metres, and of
  /// those the ones two or more map lines overlap (a wall mapped in pieces, or twice).
  std::size_t facesMapped = 0, facesMappedSeveralTimes = 0;
};

struct LineExtentOptions
{
  double angleGateDeg = 5.0;     ///< map line direction against the face's, modulo sign
  double offsetGate = 0.15;      ///< m: a point of the extent from the face's line
  double minFaceOverlap = 0.10;  ///< m: along the face, for facesMapped
  double sampleStep = 0.01;      ///< m: the extents are measured on points this far apart
};

/// The agreement of `mapLines`' extents with `faces` (see LineExtentAgreement). Throws
/// std::invalid_argument for non-positive or non-finite options.
LineExtentAgreement lineExtentAgreement(const std::vector<TrueFace>& faces,
                                        const std::vector<MapLine>& mapLines,
                                        const LineExtentOptions& options = {});

}  // namespace sonarslam::eval
