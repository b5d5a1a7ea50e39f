"""The plugin's Qt help (the .qhp that qhelpgenerator compiles into the plugin) has a section for each
filter, each pointing at the filter's own page, and the page names the filter.

Usage: python3 TestHelpPages.py PointMorph.qhp "Point Morph" "Point Correspondence" ..."""
import os
import sys
import xml.etree.ElementTree as ET

qhp, labels = sys.argv[1], sys.argv[2:]
failures = 0
root = ET.parse(qhp).getroot()
sections = {s.get("title"): s.get("ref") for s in root.iter("section")}
print("help sections: %s" % sections)
for label in labels:
    ref = sections.get(label)
    if ref is None:
        print("FAIL  no help section for %s" % label)
        failures += 1
        continue
    page = os.path.join(os.path.dirname(qhp), ref)
    text = open(page, encoding="utf-8").read() if os.path.exists(page) else ""
    ok = label in text and all(sections[o] != ref for o in labels if o != label and o in sections)
    print("%s  %s -> %s%s" % ("ok  " if ok else "FAIL", label, ref, "" if ok else " (missing, shared or not naming it)"))
    failures += 0 if ok else 1
sys.exit(1 if failures else 0)
