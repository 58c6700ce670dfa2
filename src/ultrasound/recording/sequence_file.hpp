#pragma once
// Tracked sweeps as PLUS / 3D Slicer sequence files: a MetaImage (.mha) with the frames stacked
// as a W x H x N volume of MET_UCHAR and one group of header fields per frame.
//
// The PLUS conventions (Slicer's Sequences module reads the same):
//   - the image frame is in pixels: ImageToReferenceTransform maps pixel (u, v, 0) to the
//     reference (here the robot base) in millimetres, so it carries the pixel spacing
//     (columns 0 and 1 have norms spacing_x, spacing_y in mm) and ElementSpacing is 1 1 1;
//   - per frame i (zero-padded to 4 digits): Seq_FrameNNNN_FrameNumber,
//     _Timestamp (s), _ImageStatus and _ImageToReferenceTransformStatus (OK, or INVALID when
//     the pose was not known at the frame's time), _ImageToReferenceTransform (16 numbers,
//     row-major);
//   - UltrasoundImageOrientation = MF, UltrasoundImageType = BRIGHTNESS.
// Fields of ours, which PLUS and Slicer keep as custom fields: PixelSpacingMm (sx sy, global, so
// INVALID frames keep their geometry), Seq_FrameNNNN_ForceTorque (fx fy fz N, tx ty tz N m) and
// Seq_FrameNNNN_Rho (s1 s2 d in m, psi in rad). Numbers are written to round-trip exactly.
//
// readSequenceMha reads what writeSequenceMha writes, and PLUS-written files (their frames get
// zero wrench and rho when the custom fields are absent). Errors (SequenceFileError) name the
// file, the field and the value.
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "ultrasound/recording/tracked_recorder.hpp"

namespace ius::ultrasound {

struct SequenceFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// All frames must share width, height and spacing (an error names the first frame that does
// not); at least one frame.
void writeSequenceMha(const std::filesystem::path& path, const std::vector<RecordedFrame>& frames);

std::vector<RecordedFrame> readSequenceMha(const std::filesystem::path& path);

}  // namespace ius::ultrasound
