// The hidden window: GLFW's error callback keeps the last message, so a failure says why.
#include "gl_context.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

#include "stone/model/error.h"

namespace stone::gl {

namespace {

std::string lastGlfwError;

void keep_error(int, const char* description) {
    lastGlfwError = description ? description : "unknown GLFW error";
}

}  // namespace

OffscreenContext::OffscreenContext() {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
        throw Error("OpenGL needs a display: DISPLAY is not set (run under X or xvfb-run)");
    lastGlfwError.clear();
    glfwSetErrorCallback(keep_error);
    if (!glfwInit())
        throw Error("OpenGL needs a display: cannot open '" + std::string(display) + "' (" +
                    lastGlfwError + ")");
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(16, 16, "stonelab offscreen", nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw Error("no OpenGL 3.3 core context on display '" + std::string(display) + "' (" +
                    lastGlfwError + ")");
    }
    glfwMakeContextCurrent(window_);
}

OffscreenContext::~OffscreenContext() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

}  // namespace stone::gl
