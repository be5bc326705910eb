"""Screenshot a page of the MLflow UI in headless Chromium (Debian's ``chromium``), driven over
the Chrome DevTools Protocol: wait for the page, click the named buttons and switches (e.g.
"Model training", "Show diff only"), close MLflow's assistant panel, capture the full page.

    python docs/screenshot.py URL OUT.png [--click TEXT ...] [--width 1500] [--height 2000]
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import itertools
import json
import subprocess
import tempfile
import time

import aiohttp

CLICK = """(label) => {
  const all = [...document.querySelectorAll('button, [role=switch], [role=tab], label, span')];
  const hit = all.find(e => e.textContent.trim() === label && e.offsetParent !== null);
  if (!hit) return false;
  const target = hit.closest('button, [role=switch], [role=tab], label') || hit;
  target.click();
  return true;
}"""
CLOSE_ASSISTANT = """() => {
  const buttons = [...document.querySelectorAll('button')].filter(b => {
    const r = b.getBoundingClientRect();
    return r.width > 0 && r.top < 80 && r.left > window.innerWidth * 0.75;
  });
  if (!buttons.length) return false;
  buttons.sort((a, b) => b.getBoundingClientRect().left - a.getBoundingClientRect().left)[0].click();
  return true;
}"""
SWITCH_NEXT_TO = """(label) => {
  const text = [...document.querySelectorAll('*')].find(e => e.childElementCount === 0 && e.textContent.trim() === label);
  if (!text) return false;
  const box = text.closest('div, label');
  const toggle = box && (box.querySelector('[role=switch], button, input') || box.parentElement.querySelector('[role=switch], button, input'));
  if (!toggle) return false;
  toggle.click();
  return true;
}"""


class Page:
    def __init__(self, socket: aiohttp.ClientWebSocketResponse) -> None:
        self.socket = socket
        self.ids = itertools.count(1)

    async def call(self, method: str, **params):
        message_id = next(self.ids)
        await self.socket.send_json({"id": message_id, "method": method, "params": params})
        async for message in self.socket:
            data = json.loads(message.data)
            if data.get("id") == message_id:
                if "error" in data:
                    raise RuntimeError(f"{method}: {data['error']}")
                return data.get("result", {})
        raise RuntimeError("the browser closed the connection")

    async def run(self, function: str, *args) -> object:
        expression = f"({function})(...{json.dumps(list(args))})"
        result = await self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")


async def screenshot(url: str, out: str, clicks: list[str], width: int, height: int, port: int) -> None:
    async with aiohttp.ClientSession() as session:
        for _ in range(100):
            try:
                async with session.get(f"http://127.0.0.1:{port}/json/list") as response:
                    pages = [t for t in await response.json() if t["type"] == "page"]
                    if pages:
                        break
            except aiohttp.ClientError:
                pass
            await asyncio.sleep(0.2)
        async with session.ws_connect(pages[0]["webSocketDebuggerUrl"], max_msg_size=0) as socket:
            page = Page(socket)
            await page.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)
            await page.call("Page.enable")
            await page.call("Page.navigate", url=url)
            await asyncio.sleep(10)
            print("assistant closed:", await page.run(CLOSE_ASSISTANT))
            for label in clicks:
                clicked = await page.run(CLICK, label) or await page.run(SWITCH_NEXT_TO, label)
                print(f"clicked {label!r}:", clicked)
                await asyncio.sleep(3)
            shot = await page.call("Page.captureScreenshot", format="png")
            with open(out, "wb") as f:
                f.write(base64.b64decode(shot["data"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("url")
    parser.add_argument("out")
    parser.add_argument("--click", action="append", default=[])
    parser.add_argument("--width", type=int, default=1500)
    parser.add_argument("--height", type=int, default=2000)
    parser.add_argument("--port", type=int, default=9333)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as profile:
        browser = subprocess.Popen(["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                                    f"--remote-debugging-port={args.port}", f"--user-data-dir={profile}", "about:blank"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            asyncio.run(screenshot(args.url, args.out, args.click, args.width, args.height, args.port))
        finally:
            browser.terminate()
            browser.wait(timeout=30)
            time.sleep(0.5)


if __name__ == "__main__":
    main()
