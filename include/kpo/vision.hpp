/// @file
/// Umbrella header of the vision layer: images, frames, the camera model, the `ImageSource`
/// concept and the frame → K-data pipeline. The OpenCV adapter (`kpo/vision/opencv.hpp`) is
/// not included: it needs OpenCV.
#pragma once

#include "kpo/vision/background.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/concepts.hpp"
#include "kpo/vision/debug_pictures.hpp"
#include "kpo/vision/double_counts.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/hilditch.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/merge.hpp"
#include "kpo/vision/pipeline.hpp"
#include "kpo/vision/points.hpp"
#include "kpo/vision/reorder.hpp"
#include "kpo/vision/rope_width.hpp"
#include "kpo/vision/segments.hpp"
#include "kpo/vision/skeleton_graph.hpp"
#include "kpo/vision/spurs.hpp"
#include "kpo/vision/to_kdata.hpp"
#include "kpo/vision/vertical.hpp"
