#version 330 core
// Robot box: a unit cube scaled to the box size, rotated and placed by uModel.
layout(location = 0) in vec3 aPosition;  // in [-0.5, 0.5]^3
layout(location = 1) in vec3 aNormal;

uniform mat4 uViewProj;
uniform mat4 uModel;   // translation * rotation * scale
uniform mat3 uNormalMatrix;

out vec3 vLocal;
out vec3 vLocalNormal;
out vec3 vNormal;

void main() {
  vLocal = aPosition;
  vLocalNormal = aNormal;
  vNormal = uNormalMatrix * aNormal;
  gl_Position = uViewProj * uModel * vec4(aPosition, 1.0);
}
