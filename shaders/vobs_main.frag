// One fragment per sub-cell sample: column a = gl_FragCoord.x along U, row b = gl_FragCoord.y along V.
layout(location = 0) out uint vo_result;

void main() {
  int a = int(gl_FragCoord.x);
  int b = int(gl_FragCoord.y);
  vo_result = uint(vobsSample(a, b));
}
