#!/usr/bin/python3
"""Structure of a study report's SVG and HTML files, for tests/study/study_report_test.cpp.

usage: svg_check.py OUT.json FILE...

Parses each FILE as XML with the standard library (a file that is not well-formed fails the run, exit 1) and
writes, per file: "boxes", the <g class="box"> elements in document order, each [data-condition, subject
points, outlier marks]; "group_boxes", those with a data-group, each [data-group, data-condition, subject
points]; "curves", the <g class="curve"> elements, each [data-condition, data-track, data-runs, points of its
mean polyline, points of its band polygon]; "elements", the count of each element name (namespace dropped); "text", the
concatenated character data.
"""
import json
import sys
import xml.etree.ElementTree as ET


def local(tag):
    return tag.rsplit("}", 1)[-1]


def main():
    out = {}
    for path in sys.argv[2:]:
        root = ET.parse(path).getroot()
        boxes, group_boxes, curves, elements = [], [], [], {}
        for e in root.iter():
            elements[local(e.tag)] = elements.get(local(e.tag), 0) + 1
            if local(e.tag) == "g" and e.get("class") == "box":
                circles = [c.get("class") for c in e.iter() if local(c.tag) == "circle"]
                boxes.append([e.get("data-condition"), circles.count("subject"), circles.count("outlier")])
                if e.get("data-group") is not None:
                    group_boxes.append([e.get("data-group"), e.get("data-condition"), circles.count("subject")])
            if local(e.tag) == "g" and e.get("class") == "curve":
                shapes = {local(c.tag): len(c.get("points", "").split()) for c in e.iter()}
                curves.append([e.get("data-condition"), int(e.get("data-track")), int(e.get("data-runs")),
                               shapes.get("polyline", 0), shapes.get("polygon", 0)])
        out[path] = {"boxes": boxes, "group_boxes": group_boxes, "curves": curves, "elements": elements,
                     "text": "".join(root.itertext())}
    json.dump(out, open(sys.argv[1], "w"))


if __name__ == "__main__":
    main()
