// The one header that brings OpenGL (4.5 core, through libepoxy) into the project. Only
// files under render/ include it.
#pragma once

#include <epoxy/gl.h>
