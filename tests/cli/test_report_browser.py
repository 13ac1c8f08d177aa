"""The report in a real browser: `mdnpg verify --quick` writes report.html, which headless
Chromium (Debian's `chromium`) renders with no console error and no uncaught exception, every
figure decoded (naturalWidth > 0), every internal link (#id) resolving to an element; a screenshot
of the rendering is kept beside the test's output (browser-report.png). Negative control: the same
page with a broken figure, a dangling link and a script error must be reported as such, so the
probe can fail.

The probe is a script added to a copy of the page (the report itself has none): it records
console.error calls, window errors and the checks into a <pre id="mdnpg-probe"> element, which
Chromium's --dump-dom prints.

Run as: python3 test_report_browser.py <path to mdnpg> <reference data dir>
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402

PROBE = """<script>
(function () {
  var errors = [];
  var origError = console.error;
  console.error = function () { errors.push('console.error: ' + Array.prototype.join.call(arguments, ' ')); origError.apply(console, arguments); };
  window.addEventListener('error', function (e) {
    if (e.target && e.target !== window && e.target.tagName) errors.push('resource failed: ' + e.target.tagName + ' ' + (e.target.src || e.target.href || '').slice(0, 60));
    else errors.push('uncaught: ' + e.message);
  }, true);
  window.addEventListener('load', function () {
    var imgs = Array.prototype.slice.call(document.images);
    var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).map(function (i) { return i.alt || i.src.slice(0, 40); });
    var links = Array.prototype.slice.call(document.querySelectorAll('a[href^="#"]'));
    var dangling = links.filter(function (a) { var id = decodeURIComponent(a.getAttribute('href').slice(1)); return id.length > 0 && !document.getElementById(id); }).map(function (a) { return a.getAttribute('href'); });
    var pre = document.createElement('pre');
    pre.id = 'mdnpg-probe';
    pre.textContent = JSON.stringify({errors: errors, images: imgs.length, broken: broken, links: links.length, dangling: dangling});
    document.body.appendChild(pre);
  });
})();
</script>"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def browse(exe, page, extra):
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
           "--hide-scrollbars", "--virtual-time-budget=15000", *extra, "file://" + os.path.abspath(page)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def probe(exe, html, folder, name):
    page = os.path.join(folder, name)
    with open(page, "w") as f:
        f.write(html.replace("<head>", "<head>" + PROBE, 1))
    p = browse(exe, page, ["--dump-dom"])
    m = re.search(r'<pre id="mdnpg-probe">(.*?)</pre>', p.stdout, re.S)
    if not m:
        return None, p.stderr[-800:]
    text = m.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return json.loads(text), p.stderr


exe = chromium()
check("chromium is installed (bash .ci/setup.sh --tests installs Debian's chromium)", exe is not None)
if exe:
    tmp = tempfile.mkdtemp(prefix="mdnpg-browser-")
    rc, out, err = run("verify", "--quick", "--out", tmp, timeout=1200)
    check("mdnpg verify --quick exits 0", rc == 0, err[-500:])
    report = os.path.join(tmp, "report", "report.html")
    html = open(report).read() if os.path.exists(report) else ""
    check("report.html written", len(html) > 1000)
    expected_images = len(re.findall(r"<img\b", html))
    expected_links = len(re.findall(r'<a\b[^>]*href="#', html))
    result, log = probe(exe, html, os.path.dirname(report), "probe.html")
    check("the probe ran in the browser", result is not None, log)
    if result:
        check("no console error, no failed resource, no uncaught exception", result["errors"] == [], str(result["errors"][:5]))
        check("every figure decodes", result["images"] == expected_images > 0 and result["broken"] == [],
              f"{result['images']} of {expected_images} images, broken: {result['broken'][:5]}")
        check("every internal link resolves", result["links"] == expected_links > 0 and result["dangling"] == [],
              f"{result['links']} of {expected_links} links, dangling: {result['dangling'][:5]}")
    # A screenshot of the real page (not the probe copy), kept with the test output.
    shot = os.path.join(os.getcwd(), "browser-report.png")
    p = browse(exe, report, ["--screenshot=" + shot, "--window-size=1280,3000"])
    check("screenshot written", os.path.exists(shot) and os.path.getsize(shot) > 20000,
          f"{shot}: {os.path.getsize(shot) if os.path.exists(shot) else 'missing'} bytes; {p.stderr[-300:]}")
    # Negative control: a broken figure, a dangling link and a script error are all caught.
    broken = html.replace("<body>", '<body><img alt="broken" src="data:image/png;base64,AAAA">'
                          '<a href="#no-such-section">x</a><script>undefined_function_of_nobody();</script>', 1)
    bad, log = probe(exe, broken, os.path.dirname(report), "probe-broken.html")
    check("negative control: the probe reports the broken figure, link and error",
          bad is not None and "broken" in bad["broken"] and "#no-such-section" in bad["dangling"] and
          any("undefined_function_of_nobody" in e for e in bad["errors"]), str(bad)[:500] + log[-300:])
    shutil.rmtree(tmp, ignore_errors=True)

finish()
