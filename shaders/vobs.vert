#version 450 core
// A triangle that covers the whole viewport (the quad of thesis 5.7.5; the sample positions come from
// gl_FragCoord and the problem buffer, not from interpolated colours, so that they are exact).
void main() {
  vec2 corner = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(corner, 0.0, 1.0);
}
