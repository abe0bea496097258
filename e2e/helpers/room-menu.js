/**
 * The room page's menu bar as a test uses it: on a narrow window (web/ui/compact-menu.js) its
 * items are behind the Menu button, which this opens first.
 * @module e2e/helpers/room-menu
 */

/**
 * Clicks (or, on a touch screen, taps) a menu item, opening the narrow window's menu first.
 * @param {import('playwright-core').Page} page
 * @param {string} selector the item, e.g. '#toggle-people'
 * @param {{tap?: boolean}} [o] tap instead of click (a context with hasTouch)
 */
export async function chooseMenuItem(page, selector, { tap = false } = {}) {
  const press = (s) => (tap ? page.tap(s) : page.click(s));
  if (!(await page.isVisible(selector)) && await page.isVisible('#menu-button')) {
    if (await page.getAttribute('#menu-button', 'aria-expanded') !== 'true') await press('#menu-button');
    await page.locator(selector).waitFor({ state: 'visible' });
  }
  await press(selector);
}
