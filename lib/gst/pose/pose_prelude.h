/* GST_POSE_API: marks the functions libgstpose-1.0 exports, as GST_VIDEO_API
 * does for libgstvideo. The library is built with hidden visibility
 * (-fvisibility=hidden): only what carries this macro is exported, none of the
 * C++ core (pose::) that it links in.
 */
#pragma once

#include <gst/gstconfig.h>

#ifndef GST_POSE_API
#ifdef BUILDING_GST_POSE
#define GST_POSE_API GST_API_EXPORT /* from gstconfig.h */
#else
#define GST_POSE_API GST_API_IMPORT
#endif
#endif
