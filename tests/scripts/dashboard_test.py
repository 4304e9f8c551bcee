#!/usr/bin/python3
"""The dashboard in a real browser, served by a real `deburr serve`.

In a fresh folder: finished runs (seeds 1 and 2, one on two cases and one
with validation and test sets), a job whose run keeps training (older than
the seed-2 run), a queued and a cancelled job (newer than it), and `deburr
serve` on a free port with a new token file.
Headless Chromium, in a time zone 5:45 from UTC, then loads the dashboard and
checks that
  - both tables show live work first (running, then stale runs; running,
    then queued jobs), newest first within each group, then the rest;
  - the first view, with no run in the address, selects the newest running
    run and puts it in the address without adding a history entry; a run
    named in the address is selected instead;
  - no cell of either table is cut off, at a 1400 and a 1000 px window;
  - the header's clock is UTC, 24-hour, and says so;
  - the runs table lists the runs the API lists, the live one as running;
  - the convergence chart has one point per stored generation, on either x axis;
  - the best rules shown equal `deburr best RUN --rules --json`, every value;
  - a run with validation and test sets shows its selected rules on the
    three sets side by side as `deburr best RUN --json` has them, and a run
    without them no such table;
  - the best pass draws its surface (one point per cell, not a blank canvas)
    and its forces, on a run's case and on the second case of a run with two;
  - the comparison chart overlays the ticked runs;
  - a job submitted with the form is queued (in the table and for
    `deburr jobs`), and a wrong token shows the server's error sentence;
  - a cancel button asks first, naming the job and what cancelling does to
    it: declined, nothing changes; accepted, the job is cancelled;
  - the live run, killed, shows as stale once its lease expires; then, with
    none running, the first view selects the newest run;
  - the page logs no error.
One line per check; the exit status is 0 only if every check passes.

Usage: dashboard_test.py BUILD_DIR [--screenshots DIR]
"""
import argparse
import datetime
import json
import math
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support import expected_conditions
from selenium.webdriver.support.ui import Select, WebDriverWait

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
WAIT_SECONDS = 15
JOB_TOML = "seed = 3\n[stop]\nmax_generations = 20\n"
LIVE_JOB_TOML = "[stop]\nmax_generations = 100000\n"
# The browser's time zone: 5:45 from UTC, so that a clock in local time cannot
# pass for UTC.
BROWSER_ZONE = "Asia/Kathmandu"
# The window widths at which no table cell may be cut off.
WIDTHS = (1400, 1000)


class CheckFailed(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise CheckFailed(message)


class Deburr:
    """The deburr binary on one database."""

    def __init__(self, binary, db):
        self.binary, self.db = binary, db

    def run(self, *args):
        done = subprocess.run([self.binary, *args, "--db", self.db], capture_output=True, text=True,
                              timeout=30)
        if done.returncode != 0:
            raise RuntimeError(
                f"deburr {' '.join(args)} exited {done.returncode}: {done.stderr.strip()}")
        return done.stdout

    def json(self, *args):
        return json.loads(self.run(*args, "--json"))

    def background(self, args, log):
        return subprocess.Popen([self.binary, *args, "--db", self.db], stdout=log,
                                stderr=subprocess.STDOUT, text=True)


def train(deburr, seed, name):
    deburr.run("train", "--generations", "15", "--population", "10", "--quiet", "--seed",
               str(seed), "--name", name)


def submit(deburr, folder, name, toml, *options):
    """Queues a job file of the text `toml` as `name`, with submit's `options`."""
    job_file = os.path.join(folder, f"{name}.toml")
    with open(job_file, "w") as f:
        f.write(toml)
    deburr.run("submit", job_file, "--name", name, *options)


def make_database(deburr, folder):
    """Three finished runs, named after what they are."""
    train(deburr, 1, "seed1")
    two_cases = os.path.join(folder, "two-cases.toml")
    with open(two_cases, "w") as f:
        f.write('name = "two-cases"\ncases = ["case1", "case2"]\n')
    deburr.run("train", "--config", two_cases, "--generations", "8", "--population", "8",
               "--quiet")
    held_out = os.path.join(folder, "held-out.toml")
    with open(held_out, "w") as f:
        f.write('name = "held-out"\nvalidation = ["case2"]\ntest = ["case3"]\n')
    deburr.run("train", "--config", held_out, "--generations", "2", "--population", "4",
               "--quiet")


def wait_for(predicate, what, seconds=WAIT_SECONDS):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise RuntimeError(f"timed out after {seconds} s waiting for {what}")


def start_live_job(deburr, folder):
    """A job whose run trains until its worker is killed (on one thread,
    leaving the others to the browser; its lease short, so that the run soon
    shows as stale once killed). The worker takes this job only, so that the
    jobs queued after it stay queued."""
    submit(deburr, folder, "live", LIVE_JOB_TOML)
    log = open(os.path.join(folder, "worker.log"), "w")
    process = deburr.background(["worker", "--max-jobs", "1", "--threads", "1", "--heartbeat",
                                 "0.25", "--lease-timeout", "2", "--quiet"], log)
    wait_for(lambda: any(r["name"] == "live" and r["generations"] > 0 for r in deburr.json("runs")),
             "the live run's first generation")
    return process


def add_newer_work(deburr, folder):
    """A finished run and two jobs newer than the live ones, so that live work
    first differs from newest first: one job stays queued, one is cancelled."""
    train(deburr, 2, "seed2")
    submit(deburr, folder, "later", JOB_TOML, "--seeds", "5-6")
    cancelled = min(j["id"] for j in deburr.json("jobs") if j["name"].startswith("later"))
    deburr.run("cancel", str(cancelled))


def start_server(deburr, folder, token_file):
    """`deburr serve` on a free port: its process and its URL (from its first lines)."""
    log_path = os.path.join(folder, "serve.log")
    process = deburr.background(["serve", "--listen", "127.0.0.1:0", "--token-file", token_file],
                                open(log_path, "w"))

    def url():
        if process.poll() is not None:
            raise RuntimeError(f"deburr serve exited {process.returncode}: {open(log_path).read()}")
        for word in open(log_path).read().split():
            if word.startswith("http://"):
                return word.rstrip("/") + "/"
        return None

    return process, wait_for(url, "deburr serve to print its URL")


def stop(process):
    if process and process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


class Api:
    def __init__(self, url):
        self.url = url

    def get(self, path):
        with urllib.request.urlopen(self.url + path.lstrip("/"), timeout=30) as response:
            return json.load(response)

    def error_of(self, method, path, body, token):
        """The error sentence the server answers a request with."""
        request = urllib.request.Request(self.url + path.lstrip("/"), data=body.encode(),
                                         method=method,
                                         headers={"Authorization": f"Bearer {token}"})
        try:
            urllib.request.urlopen(request, timeout=30)
        except urllib.error.HTTPError as e:
            return json.load(e)["error"]
        raise RuntimeError(f"{method} {path} with the token '{token}' succeeded")


def start_browser(folder):
    """Headless Chromium, its temporary files in `folder` (it leaves some behind)."""
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ["--headless=new", "--disable-dev-shm-usage", "--window-size=1400,1000",
                 "--disable-gpu", "--no-first-run"]:
        options.add_argument(flag)
    if os.geteuid() == 0:
        options.add_argument("--no-sandbox")  # Chromium's sandbox refuses root
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(CHROMEDRIVER, env=dict(os.environ, TMPDIR=folder, TZ=BROWSER_ZONE))
    return webdriver.Chrome(service=service, options=options)


class Dashboard:
    """The page, and what the checks ask of it."""

    def __init__(self, driver, url):
        self.driver, self.url = driver, url
        self.load(url)

    def load(self, address):
        """Opens `address` as a new page, and waits for its first poll."""
        self.driver.get("about:blank")  # so that an address differing by its hash loads anew
        # The tab's history before the page, to tell what its first view adds.
        self.history_before = self.js("return history.length")
        self.driver.get(address)
        self.wait(lambda: self.js("return document.body.dataset.loaded === 'true'"),
                  "the first poll")

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def wait(self, predicate, what):
        try:
            return WebDriverWait(self.driver, WAIT_SECONDS, poll_frequency=0.1).until(
                lambda _: predicate())
        except TimeoutException:
            raise CheckFailed(f"timed out after {WAIT_SECONDS} s waiting for {what}") from None

    def find(self, selector):
        return self.driver.find_element(By.CSS_SELECTOR, selector)

    def attribute(self, selector, name):
        return self.js("const e = document.querySelector(arguments[0]);"
                       "return e ? e.getAttribute(arguments[1]) : null;", selector, name)

    def rows(self, chart):
        return self.js(f"const g = window.deburrCharts.{chart}; return g ? g.numRows() : null;")

    def select_run(self, run_id):
        self.find(f'#runs tr[data-run-id="{run_id}"] td:nth-child(3)').click()
        self.wait(lambda: self.attribute("#run-detail", "data-loaded") == str(run_id),
                  f"run {run_id} to load")
        self.wait(lambda: self.attribute("#pass", "data-loaded") == f"{run_id}:0",
                  f"the pass of run {run_id} to load")

    def colored_pixels(self, chart):
        """The most pixels of a colour (not white, grey or black) on one canvas of the chart."""
        return self.js("""
            let most = 0;
            for (const canvas of document.querySelectorAll(arguments[0] + ' canvas')) {
              const { width, height } = canvas;
              const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
              let count = 0;
              for (let i = 0; i < data.length; i += 4) {
                const [r, g, b, a] = [data[i], data[i + 1], data[i + 2], data[i + 3]];
                if (a > 0 && Math.max(r, g, b) - Math.min(r, g, b) > 60) ++count;
              }
              most = Math.max(most, count);
            }
            return most;""", f"#{chart}-chart")

    def shown_rules(self):
        return self.js("""
            const number = (text) => text === '-inf' || text === 'inf' ? null : Number(text);
            return [...document.querySelectorAll('#rules table[data-table]')].map((t) => ({
              table: t.dataset.table, input: t.dataset.input, unit: t.dataset.unit,
              scale: Number(t.dataset.scale),
              regions: [...t.querySelectorAll('tbody tr')].map((r) => ({
                lower: number(r.dataset.lower), upper: number(r.dataset.upper),
                table_units: Number(r.querySelector('[data-table-units]').dataset.tableUnits),
                si: Number(r.querySelector('[data-si]').dataset.si),
              })),
            }));""")

    def fill(self, selector, text):
        field = self.find(selector)
        field.clear()
        field.send_keys(text)

    def submit(self, token, name="", priority="", seeds=""):
        """Submits the job file with the form: the outcome and the message shown."""
        self.js("document.querySelector('#job-toml').value = arguments[0];", JOB_TOML)
        for selector, text in [("#job-name", name), ("#job-priority", priority),
                               ("#job-seeds", seeds), ("#token", token)]:
            self.fill(selector, text)
        self.find("#submit-button").click()
        self.wait(lambda: self.attribute("#submit-result", "data-outcome") in ("ok", "error"),
                  "the server's answer to the submission")
        return self.attribute("#submit-result", "data-outcome"), self.find("#submit-result").text

    def job_state(self, job_id):
        return self.attribute(f'#jobs tr[data-job-id="{job_id}"]', "data-state")

    def shown_ids(self, table):
        """The ids of the table's rows, top to bottom."""
        key = {"runs": "runId", "jobs": "jobId"}[table]
        return self.js(f"return [...document.querySelectorAll('#{table} tbody tr')]"
                       f".map((r) => Number(r.dataset.{key}));")

    def cut_off_cells(self):
        """The columns (table: header) with a cell that does not fit: past the
        right edge of its table's box or of the window, or its content wider
        than itself."""
        return self.js("""
            const problems = new Set();
            for (const table of document.querySelectorAll('#runs, #jobs')) {
              const box = table.parentElement.getBoundingClientRect();
              const right = Math.min(box.right, document.documentElement.clientWidth);
              const headers = [...table.tHead.rows[0].cells]
                .map((c, i) => c.textContent.replace(/\u00ad/g, '') || `column ${i + 1}`);
              for (const row of table.rows) {
                [...row.cells].forEach((cell, i) => {
                  if (cell.getBoundingClientRect().right > right + 0.5
                      || cell.scrollWidth > cell.clientWidth) {
                    problems.add(`${table.id}: ${headers[i]}`);
                  }
                });
              }
            }
            return [...problems];""")

    def click_cancel(self, job_id):
        """Clicks the job's cancel button: the confirmation it asks for."""
        self.find(f'#jobs tr[data-job-id="{job_id}"] button.cancel').click()
        try:
            return WebDriverWait(self.driver, WAIT_SECONDS, poll_frequency=0.1).until(
                expected_conditions.alert_is_present())
        except TimeoutException:
            raise CheckFailed(f"cancelling job {job_id} asks for no confirmation") from None

    def screenshot(self, folder, name, selector=None):
        # A window as tall as the page, so that nothing is cut off; twice, since
        # the page's layout (its height too) follows the window's.
        for _ in range(2):
            frame, height = self.js("return [outerHeight - innerHeight,"
                                    " document.documentElement.scrollHeight]")
            self.driver.set_window_size(1400, height + frame)
        path = os.path.join(folder, name)
        if selector:
            self.find(selector).screenshot(path)
        else:
            self.driver.save_screenshot(path)
        return path


def close(a, b):
    if a is None or b is None:
        return a is b
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-300)


def compare_rules(shown, expected):
    """Every difference between the rule tables shown and those of `deburr best`."""
    problems = []
    if [t["table"] for t in shown] != [t["table"] for t in expected]:
        return [f"tables {[t['table'] for t in shown]}, not {[t['table'] for t in expected]}"]
    for got, want in zip(shown, expected):
        name = want["table"]
        for key in ("input", "unit"):
            if got[key] != want[key]:
                problems.append(f"{name}: {key} {got[key]!r}, not {want[key]!r}")
        if not close(got["scale"], want["scale"]):
            problems.append(f"{name}: scale {got['scale']}, not {want['scale']}")
        if len(got["regions"]) != len(want["regions"]):
            problems.append(f"{name}: {len(got['regions'])} regions, not {len(want['regions'])}")
            continue
        for i, (g, w) in enumerate(zip(got["regions"], want["regions"])):
            for key in ("lower", "upper", "table_units", "si"):
                if not close(g[key], w[key]):
                    problems.append(f"{name} region {i + 1}: {key} {g[key]}, not {w[key]}")
    return problems


def live_first(items, group_of, live_groups):
    """The ids in the order the dashboard shows them: the live groups in
    their order, then the rest; the newest (highest id) first within each."""
    def rank(item):
        group = group_of(item)
        return live_groups.index(group) if group in live_groups else len(live_groups)
    return [item["id"] for item in sorted(items, key=lambda item: (rank(item), -item["id"]))]


def run_status(run):
    """As the dashboard shows it: stale where the API says so."""
    return "stale" if run["stale"] else run["status"]


def stored_generations(db, run_id):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as connection:
        return connection.execute("SELECT count(*) FROM generations WHERE run_id = ?",
                                  (run_id,)).fetchone()[0]


class Checks:
    def __init__(self, page, api, deburr, runs, token):
        self.page, self.api, self.deburr, self.runs, self.token = page, api, deburr, runs, token
        self.failures = 0

    def check(self, name, body):
        try:
            detail = body()
            print(f"ok    {name}: {detail}")
        except CheckFailed as e:
            self.failures += 1
            print(f"FAIL  {name}: {e}")
        except Exception as e:  # the page or the server did not answer as expected
            self.failures += 1
            print(f"FAIL  {name}: {type(e).__name__}: {getattr(e, 'msg', None) or e}")

    def expected_runs(self):
        return live_first(self.api.get("/api/runs"), run_status, ["running", "stale"])

    def expected_jobs(self):
        return live_first(self.api.get("/api/jobs"), lambda job: job["state"],
                          ["running", "queued"])

    def expect_order(self, table, expected):
        """Waits for the table to show its rows in the order `expected()` says."""
        try:
            self.page.wait(lambda: self.page.shown_ids(table) == expected(), f"the {table} order")
        except CheckFailed:
            raise CheckFailed(f"the {table} table shows {self.page.shown_ids(table)}, "
                              f"not {expected()}") from None

    def order(self):
        live, newest = self.runs["live"], max(self.runs.values())
        expect(live != newest, f"the live run {live} is the newest: the order is not tested")
        states = {j["state"] for j in self.api.get("/api/jobs")}
        expect({"running", "queued", "cancelled"} <= states, f"the jobs are {states} only")
        self.expect_order("runs", self.expected_runs)
        self.expect_order("jobs", self.expected_jobs)
        return (f"runs {self.page.shown_ids('runs')}, jobs {self.page.shown_ids('jobs')}: "
                "live first, newest first within each group")

    def first_selection(self):
        live = self.runs["live"]
        selected = self.page.attribute("#runs tr.selected", "data-run-id")
        expect(selected == str(live), f"the first view selects run {selected}, not the live {live}")
        hash_ = self.page.js("return location.hash")
        expect(hash_ == f"#run={live}", f"the address says '{hash_}', not '#run={live}'")
        added = self.page.js("return history.length") - self.page.history_before
        expect(added == 1, f"opening the dashboard added {added} history entries, not 1")
        self.page.wait(lambda: self.page.attribute("#run-detail", "data-loaded") == str(live),
                       f"the live run {live} to be shown")
        named = self.runs["seed1"]
        self.page.load(f"{self.page.url}#run={named}")
        selected = self.page.attribute("#runs tr.selected", "data-run-id")
        expect(selected == str(named), f"#run={named} in the address selects run {selected}")
        hash_ = self.page.js("return location.hash")
        expect(hash_ == f"#run={named}", f"the address became '{hash_}'")
        return (f"run {live} (the newest running) selected and in the address, one history "
                f"entry; #run={named} selects run {named}")

    def first_selection_none_running(self):
        newest = max(self.runs.values())
        statuses = {run_status(r) for r in self.api.get("/api/runs")}
        expect("running" not in statuses, f"runs are {statuses}: one is still running")
        self.page.load(self.page.url)
        selected = self.page.attribute("#runs tr.selected", "data-run-id")
        expect(selected == str(newest), f"the first view selects run {selected}, not {newest}")
        hash_ = self.page.js("return location.hash")
        expect(hash_ == f"#run={newest}", f"the address says '{hash_}', not '#run={newest}'")
        return f"with none running, the newest run {newest} selected and in the address"

    def nothing_cut_off(self):
        try:
            for width in WIDTHS:
                self.page.driver.set_window_size(width, 1000)
                cut = self.page.cut_off_cells()
                expect(not cut, f"at {width} px cut off: {', '.join(cut)}")
        finally:
            self.page.driver.set_window_size(WIDTHS[0], 1000)
        return f"every cell of both tables fits at {' and '.join(map(str, WIDTHS))} px"

    def clock(self):
        shown, instant, offset = self.page.js(
            "const t = document.querySelector('#connection time');"
            "return [document.querySelector('#connection').textContent,"
            " t && t.dateTime, new Date().getTimezoneOffset()];")
        expect(offset != 0, f"the browser's zone {BROWSER_ZONE} is UTC: the check cannot tell")
        match = re.fullmatch(r"updated (\d{2}:\d{2}:\d{2}) UTC", shown)
        expect(match, f"the clock says '{shown}', not 'updated HH:MM:SS UTC'")
        utc = datetime.datetime.fromisoformat(instant.replace("Z", "+00:00")).strftime("%H:%M:%S")
        expect(match[1] == utc, f"the clock says {match[1]} for {instant}, not {utc}")
        return f"'{shown}' for {instant}, in a browser {-offset} minutes from UTC"

    def tables(self):
        listed = {str(r["id"]): r for r in self.api.get("/api/runs")}
        shown = self.page.js("return [...document.querySelectorAll('#runs tr[data-run-id]')]"
                             ".map((r) => [r.dataset.runId, r.dataset.status]);")
        expect(sorted(i for i, _ in shown) == sorted(listed),
               f"runs shown {shown}, listed {sorted(listed)}")
        live = dict(shown)[str(self.runs["live"])]
        expect(live == "running", f"the live run shows as {live}, not running")
        return f"{len(shown)} runs, the live one running"

    def convergence(self):
        run = self.runs["seed1"]
        self.page.select_run(run)
        page = self.api.get(f"/api/runs/{run}/generations?offset=0&limit=10000")
        stored = stored_generations(self.deburr.db, run)
        rows = self.page.rows("convergence")
        expect(page["total"] == stored,
               f"the API has {page['total']} generations, the database {stored}")
        expect(rows == stored, f"{rows} points for {stored} stored generations")
        self.page.find("#x-evaluations").click()
        first = page["generations"][0]["evaluations"]
        first_x = "return window.deburrCharts.convergence.getValue(0, 0)"
        self.page.wait(lambda: self.page.js(first_x) == first, "evaluations on the x axis")
        rows_by_evaluations = self.page.rows("convergence")
        self.page.find("#x-evaluations").click()
        expect(rows_by_evaluations == stored,
               f"{rows_by_evaluations} points against evaluations for {stored} generations")
        return (f"run {run}: {rows} points for {stored} stored generations, by generation and "
                "by evaluations")

    def rules(self):
        run = self.runs["seed1"]
        expected = self.deburr.json("best", str(run), "--rules")["rules"]
        problems = compare_rules(self.page.shown_rules(), expected)
        expect(not problems, "; ".join(problems[:5]))
        regions = sum(len(t["regions"]) for t in expected)
        return (f"run {run}: {len(expected)} tables, {regions} regions equal "
                "deburr best --rules --json")

    def held_out(self):
        run = self.runs["held-out"]
        self.page.select_run(run)
        self.page.wait(lambda: self.page.attribute("#held-out", "hidden") is None,
                       "the held-out table to show")
        expected = self.deburr.json("best", str(run))["held_out"]
        shown = self.page.js("""
            const cells = {};
            for (const row of document.querySelectorAll('#held-out-table tbody tr')) {
              cells[row.dataset.row] = Object.fromEntries([...row.querySelectorAll('td')]
                .map((td) => [td.dataset.set || 'all', td.textContent]));
            }
            return cells;""")
        for set_ in ("training", "validation", "test"):
            fitness = float(shown["fitness"][set_])
            expect(math.isclose(fitness, expected[set_]["fitness"], rel_tol=1e-5),
                   f"{set_} fitness shows {fitness}, deburr best says "
                   f"{expected[set_]['fitness']}")
            expect(shown["workpieces"][set_] == "1",
                   f"{set_} shows {shown['workpieces'][set_]} workpieces, not 1")
        expect("gap" in shown, "no training − test row")
        expect("feasible" not in shown, "a feasible row for a run without constraints")
        self.page.select_run(self.runs["seed1"])
        self.page.wait(lambda: self.page.attribute("#held-out", "hidden") is not None,
                       "the held-out table to hide for a run without held-out sets")
        return (f"run {run}: training, validation and test side by side as deburr best says; "
                f"hidden for run {self.runs['seed1']}")

    def pass_charts(self, run, case):
        expected = self.api.get(f"/api/runs/{run}/best/pass?case={case}")
        cells, instants = len(expected["surface"]["x2"]), len(expected["trace"]["t"])
        surface, forces = self.page.rows("surface"), self.page.rows("forces")
        expect(surface == cells, f"the surface chart has {surface} points for {cells} cells")
        expect(forces == instants, f"the forces chart has {forces} points for {instants} instants")
        for chart in ("surface", "forces"):
            pixels = self.page.colored_pixels(chart)
            expect(pixels > 200, f"the {chart} chart's canvas is blank ({pixels} coloured pixels)")
        shown = self.page.find("#pass-summary").text
        expect(shown.startswith(expected["case"]),
               f"the pass summary '{shown}' is not of {expected['case']}")
        return f"{expected['case']}: {cells} surface cells, {instants} force samples, drawn"

    def surface(self):
        return self.pass_charts(self.runs["seed1"], 0)

    def second_case(self):
        run = self.runs["two-cases"]
        self.page.select_run(run)
        Select(self.page.find("#pass-case")).select_by_value("1")
        self.page.wait(lambda: self.page.attribute("#pass", "data-loaded") == f"{run}:1",
                       "the pass on the second case")
        return f"run {run}, " + self.pass_charts(run, 1)

    def comparison(self):
        ids = [self.runs["seed1"], self.runs["seed2"]]
        for run in ids:
            self.page.find(f'#runs tr[data-run-id="{run}"] input[type=checkbox]').click()
        wanted = ",".join(map(str, sorted(ids)))
        self.page.wait(lambda: self.page.attribute("#comparison-chart", "data-runs") == wanted,
                       "the comparison of the ticked runs")
        gens = set()
        for run in ids:
            gens |= {g["gen"] for g in self.api.get(f"/api/runs/{run}/generations")["generations"]}
        rows = self.page.rows("comparison")
        series = self.page.js("return window.deburrCharts.comparison.getLabels().length - 1")
        expect(series == len(ids), f"{series} series for {len(ids)} ticked runs")
        expect(rows == len(gens), f"{rows} points for {len(gens)} generations")
        return f"runs {wanted}: {series} curves over {rows} generations"

    def submit(self):
        outcome, message = self.page.submit(self.token, name="from-dashboard", priority="5",
                                            seeds="3-4")
        expect(outcome == "ok", f"the submission failed: {message}")
        ids = self.page.attribute("#submit-result", "data-ids").split(",")
        expect(len(ids) == 2, f"seeds 3-4 queued {ids}, not two jobs")
        for job in ids:
            self.page.wait(lambda: self.page.job_state(job) == "queued",
                           f"job {job} queued in the table")
        listed = {str(j["id"]): j for j in self.deburr.json("jobs")}
        for job in ids:
            expect(job in listed, f"deburr jobs does not list job {job}")
            state, priority = listed[job]["state"], listed[job]["priority"]
            expect(state == "queued", f"deburr jobs lists job {job} as {state}")
            expect(priority == 5, f"job {job} has priority {priority}, not 5")
        self.submitted = ids
        return f"jobs {', '.join(ids)} queued in the table and in deburr jobs ('{message}')"

    def confirmation(self, job_id, effect):
        """Clicks the job's cancel button and checks what it asks."""
        job = next(j for j in self.api.get("/api/jobs") if str(j["id"]) == str(job_id))
        alert = self.page.click_cancel(job_id)
        text = alert.text
        for part in (f"job {job_id}", job["name"], effect):
            if part not in text:
                alert.dismiss()
                raise CheckFailed(f"cancelling job {job_id} asks '{text}', without '{part}'")
        return alert

    def cancel(self):
        kept, cancelled = self.submitted
        running = str(next(j["id"] for j in self.api.get("/api/jobs") if j["state"] == "running"))
        self.confirmation(running, "next generation boundary").dismiss()
        self.confirmation(kept, "at once").dismiss()
        self.confirmation(cancelled, "at once").accept()
        self.page.wait(lambda: self.page.job_state(cancelled) == "cancelled",
                       f"job {cancelled} cancelled")
        listed = {str(j["id"]): j["state"] for j in self.deburr.json("jobs")}
        expect(listed[cancelled] == "cancelled",
               f"deburr jobs lists job {cancelled} as {listed[cancelled]}")
        for job, state in [(kept, "queued"), (running, "running")]:
            expect(listed[job] == state, f"job {job}, its cancel declined, became {listed[job]}")
            shown = self.page.job_state(job)
            expect(shown == state, f"job {job}, its cancel declined, shows as {shown}")
        message = self.page.find("#jobs-message").text
        expect(message == f"Job {cancelled} cancelled.", f"the jobs table says '{message}'")
        self.expect_order("jobs", self.expected_jobs)
        return (f"declined for jobs {running} (running) and {kept} (queued), which kept their "
                f"state; accepted for job {cancelled}, cancelled and moved among the ended")

    def wrong_token(self):
        sentence = self.api.error_of("POST", "/api/jobs", JOB_TOML, "wrong")
        outcome, message = self.page.submit("wrong")
        expect(outcome == "error", f"a wrong token gave '{outcome}': {message}")
        expect(message == sentence, f"the page shows '{message}', the server said '{sentence}'")
        return f"shows '{message}'"

    def stale(self, live):
        run = self.runs["live"]
        live.kill()
        live.wait()
        row = f'#runs tr[data-run-id="{run}"]'
        self.page.wait(lambda: self.page.attribute(row, "data-status") == "stale",
                       f"the killed run {run} to show as stale")
        listed = next(r for r in self.deburr.json("runs") if r["id"] == run)
        lease = listed["lease"]
        expect(lease and not lease["held"], f"deburr runs gives the killed run the lease {lease}")
        expect(listed["stale"], f"deburr runs gives the killed run stale {listed['stale']}")
        return f"run {run}, killed, shows as stale once its lease expired"

    def console(self):
        # The browser logs the request refused for its wrong token, as it should.
        errors = [e["message"] for e in self.page.driver.get_log("browser")
                  if e["level"] == "SEVERE" and "status of 401" not in e["message"]]
        expect(not errors, "; ".join(errors[:3]))
        return "no errors logged"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("build_dir")
    parser.add_argument("--screenshots", metavar="DIR")
    args = parser.parse_args()

    folder = tempfile.mkdtemp(prefix="deburr-dashboard-")
    deburr = Deburr(os.path.join(args.build_dir, "cli", "deburr"),
                    os.path.join(folder, "results.db"))
    live = server = driver = None
    failures = 1
    try:
        make_database(deburr, folder)
        live = start_live_job(deburr, folder)
        add_newer_work(deburr, folder)
        runs = {run["name"]: run["id"] for run in deburr.json("runs")}
        token_file = os.path.join(folder, "token")
        server, url = start_server(deburr, folder, token_file)
        token = open(token_file).read().strip()
        driver = start_browser(folder)
        page = Dashboard(driver, url)
        checks = Checks(page, Api(url), deburr, runs, token)

        checks.check("order", checks.order)
        if args.screenshots:
            os.makedirs(args.screenshots, exist_ok=True)
            driver.save_screenshot(os.path.join(args.screenshots, "dashboard-first-view.png"))
        checks.check("first selection", checks.first_selection)
        checks.check("nothing cut off", checks.nothing_cut_off)
        checks.check("clock", checks.clock)
        checks.check("tables", checks.tables)
        checks.check("convergence", checks.convergence)
        checks.check("rules", checks.rules)
        checks.check("surface", checks.surface)
        if args.screenshots:
            page.screenshot(args.screenshots, "dashboard-run.png", "#run-detail")
            page.screenshot(args.screenshots, "dashboard-pass.png", "#pass")
        checks.check("held-out sets", checks.held_out)
        checks.check("second case", checks.second_case)
        checks.check("comparison", checks.comparison)
        checks.check("wrong token", checks.wrong_token)
        checks.check("submit", checks.submit)
        checks.check("cancel", checks.cancel)
        checks.check("stale", lambda: checks.stale(live))
        if args.screenshots:  # before a new page forgets the ticked runs
            page.select_run(runs["seed1"])
            shot = page.screenshot(args.screenshots, "dashboard-overview.png")
            print(f"screenshots in {os.path.dirname(shot)}")
        checks.check("first selection, none running", checks.first_selection_none_running)
        checks.check("console", checks.console)
        failures = checks.failures
    except Exception as e:  # a step the checks rely on failed: report it, and clean up
        print(f"FAIL  setup: {e}")
    finally:
        if driver:
            driver.quit()
        stop(server)
        stop(live)
    if failures:
        print(f"{failures} check(s) failed; the database and logs are in {folder}")
        return 1
    shutil.rmtree(folder)
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
