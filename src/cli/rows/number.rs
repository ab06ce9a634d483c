//! Number parsing for the rows: plain decimals by an exact fast path
//! (Clinger's), cells of a learnt `DDD.DDDD` layout eight bytes at a time
//! (SWAR) or four cells at a time with AVX2, whole rows in one pass.

/// Powers of ten exactly representable in an f64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// 10^k for the up to eight digits [`digits_value`] reads at once.
const POW10_U64: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// How many of the eight bytes of `word` (little-endian: the first byte is
/// the lowest) are ASCII digits before the first that is not.  Per byte,
/// `b − '0'` has its top bit set when `b < '0'`, and `b − '0' + 0x76` when
/// `b > '9'`; below the first non-digit no byte borrows or carries, so the
/// lowest flagged byte is exact (bytes above it may be garbage: ignored).
#[inline]
fn leading_digits(word: u64) -> usize {
    let d = word.wrapping_sub(0x3030_3030_3030_3030);
    let flags = (d | d.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
    (flags.trailing_zeros() / 8) as usize
}

/// The value of the first `k` (1..=8) bytes of `word`, ASCII digits: moved
/// to the top so that they read as an eight-digit number with leading
/// zeros, then combined in pairs, quads and halves by three multiplications
/// (the SWAR method of simdjson and fast_float).
#[inline]
fn digits_value(word: u64, k: usize) -> u64 {
    combine_digits(word.wrapping_sub(0x3030_3030_3030_3030), k)
}

/// [`digits_value`] of digit values (0..=9 per byte) rather than ASCII.
#[inline]
fn combine_digits(d: u64, k: usize) -> u64 {
    let v = d << (8 * (8 - k));
    let v = v.wrapping_mul(10).wrapping_add(v >> 8);
    let lo = (v & 0x0000_00ff_0000_00ff).wrapping_mul(100 + (1_000_000 << 32));
    let hi = ((v >> 16) & 0x0000_00ff_0000_00ff).wrapping_mul(1 + (10_000 << 32));
    lo.wrapping_add(hi) >> 32
}

/// The layout of a cell `DDD.DDDD` (no sign or blanks) of at most eight
/// bytes, learnt from one cell and tried first on the next: columns of a
/// file tend to share it, and checking a known layout takes a few word
/// operations and one predictable branch, where finding it takes a chain
/// of dependent steps per cell.
#[derive(Clone, Copy)]
struct Shape {
    /// Bytes of the cell (digits and dot).
    width: usize,
    /// Integer digits (the dot's index).
    int: usize,
    /// 0xff over the cell's digit bytes.
    digits: u64,
    /// 0xff over the integer digits' bytes.
    low: u64,
    /// 10^fraction digits.
    scale: f64,
}

impl Shape {
    fn new(int: usize, frac: usize) -> Option<Shape> {
        let width = int + 1 + frac;
        if !(2..=8).contains(&width) {
            return None;
        }
        let bytes = |k: usize| if k == 0 { 0 } else { u64::MAX >> (64 - 8 * k) };
        Some(Shape {
            width,
            int,
            digits: bytes(width) & !(0xff << (8 * int)),
            low: bytes(int),
            scale: POW10[frac],
        })
    }

    /// The digits of `word`'s first bytes as an integer (divided by
    /// `scale` it is the value) if they have this layout (the byte after
    /// them is the caller's to check).
    #[inline]
    fn digits(&self, word: u64) -> Option<f64> {
        let y = word ^ 0x3030_3030_3030_3030;
        // Per byte, exactly: a digit's `y` is 0..=9, i.e. a clear high
        // nibble and a low nibble that 6 does not carry out of.
        let bad = (y & 0xf0f0_f0f0_f0f0_f0f0)
            | ((y & 0x0f0f_0f0f_0f0f_0f0f).wrapping_add(0x0606_0606_0606_0606)
                & 0x1010_1010_1010_1010);
        if bad & self.digits != 0 || (word >> (8 * self.int)) as u8 != b'.' {
            return None;
        }
        // The digits without the dot, in the low `width - 1` bytes.
        let packed = (y & self.low) | ((y >> 8) & !self.low);
        let mantissa = combine_digits(packed, self.width - 1);
        Some((mantissa as i64) as f64)
    }
}

/// Plain decimals (`-0.375522`, `12`, `3.`) with at most 15 digits: the
/// digits as an exact integer over an exact power of ten, one correctly
/// rounded division — the same f64 `str::parse` gives (Clinger's fast path).
/// Anything else (exponents, long mantissas, inf, nan, junk): None.
#[inline]
pub(super) fn fast_f64(s: &[u8]) -> Option<f64> {
    let (negative, s) = match s.first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    let mut decimals = 0usize;
    let mut dot = false;
    for &b in s {
        match b {
            b'0'..=b'9' => {
                mantissa = mantissa * 10 + u64::from(b - b'0');
                digits += 1;
                decimals += usize::from(dot);
            }
            b'.' if !dot => dot = true,
            _ => return None,
        }
    }
    if digits == 0 || digits > 15 {
        return None;
    }
    let v = mantissa as f64 / POW10[decimals];
    Some(if negative { -v } else { v })
}

/// `values[i] /= by[i]`, compiled for AVX-512, AVX2 and the baseline and
/// chosen at run time (multiversion): each quotient correctly rounded, as
/// one at a time, several to an instruction.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+avx"))]
fn divide(values: &mut [f64], by: &[f64]) {
    for (v, d) in values.iter_mut().zip(by) {
        *v /= *d;
    }
}

/// The whole row of numbers in one pass, every cell a plain decimal (see
/// [`fast_f64`]) with exactly `values.len()` cells; false sends the row to
/// the general parser (which also reports what is wrong).  Each cell's
/// digits go to `values` and its power of ten to `by` (scratch of the same
/// length); one [`divide`] at the end gives the values: the divisions, the
/// slowest step one by one, then run several to an instruction.
#[inline]
pub(super) fn parse_plain_row(
    bytes: &[u8],
    delimiter: u8,
    values: &mut [f64],
    by: &mut [f64],
) -> bool {
    if by.len() != values.len() {
        return false;
    }
    let n = bytes.len();
    let mut pos = 0;
    let blank = |b: u8| b == b' ' || (b == b'\t' && delimiter != b'\t');
    let last = values.len().wrapping_sub(1);
    let mut shape: Option<Shape> = None;
    let mut j = 0;
    while j < values.len() {
        // The previous cell's layout, then a delimiter: those cells are done.
        if let Some(s) = shape
            && j < last
        {
            let (k, next) = shape_run(
                bytes,
                pos,
                s,
                delimiter,
                (&mut values[j..last], &mut by[j..last]),
            );
            j += k;
            pos = next;
        }
        let (slot, div) = (&mut values[j], &mut by[j]);
        let cell_start = pos;
        while pos < n && blank(bytes[pos]) {
            pos += 1;
        }
        let negative = pos < n && bytes[pos] == b'-';
        if pos < n && (bytes[pos] == b'-' || bytes[pos] == b'+') {
            pos += 1;
        }
        let mut mantissa: u64 = 0;
        let int_start = pos;
        while pos < n && bytes[pos].is_ascii_digit() {
            mantissa = mantissa
                .wrapping_mul(10)
                .wrapping_add(u64::from(bytes[pos] - b'0'));
            pos += 1;
        }
        let mut digits = pos - int_start;
        let mut decimals = 0;
        let dotted = pos < n && bytes[pos] == b'.';
        if dotted {
            pos += 1;
            let frac_start = pos;
            // Eight bytes at a time while eight remain (`0.375522,` takes
            // one step), then byte by byte; overflow wraps, and more than 15
            // digits go to the general parser below anyway.
            while pos + 8 <= n {
                let word = u64::from_le_bytes(bytes[pos..pos + 8].try_into().unwrap_or([0; 8]));
                let k = leading_digits(word);
                if k == 0 {
                    break;
                }
                mantissa = mantissa
                    .wrapping_mul(POW10_U64[k])
                    .wrapping_add(digits_value(word, k));
                pos += k;
                if k < 8 {
                    break;
                }
            }
            while pos < n && bytes[pos].is_ascii_digit() {
                mantissa = mantissa
                    .wrapping_mul(10)
                    .wrapping_add(u64::from(bytes[pos] - b'0'));
                pos += 1;
            }
            decimals = pos - frac_start;
            digits += decimals;
        }
        // 15 digits: the mantissa is exact (< 2^53), 10^decimals too.
        if digits == 0 || digits > 15 {
            return false;
        }
        // Below 2^53 the signed conversion is exact (and cheaper than the
        // unsigned one without AVX-512); −m / 10^d is −(m / 10^d) exactly.
        let m = (mantissa as i64) as f64;
        *slot = if negative { -m } else { m };
        *div = POW10[decimals];
        // A bare `DDD.DDDD` cell: its layout is tried on the next one.
        shape = if dotted && int_start == cell_start {
            Shape::new(digits - decimals, decimals)
        } else {
            None
        };
        while pos < n && blank(bytes[pos]) {
            pos += 1;
        }
        if j == last {
            if pos != n {
                return false;
            }
            divide(values, by);
            return true;
        }
        if pos >= n || bytes[pos] != delimiter {
            return false;
        }
        pos += 1;
        j += 1;
    }
    false
}

/// The cells from `pos` on that have layout `s` and a delimiter after
/// them, into `values` and `by` (at most as many as they hold): how many,
/// and where the next cell starts.  Four cells at a time with AVX2 where
/// the CPU has it ([`shape_run_avx2`]), then (or else) one at a time
/// ([`shape_run_scalar`], the reference the other is tested against).
fn shape_run(
    bytes: &[u8],
    pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    #[cfg(target_arch = "x86_64")]
    if prism::simd::level() >= prism::simd::Level::Avx2 {
        // SAFETY: the level says the CPU has AVX2.
        let (k, next) =
            unsafe { shape_run_avx2(bytes, pos, s, delimiter, (&mut *values, &mut *by)) };
        let (more, next) =
            shape_run_scalar(bytes, next, s, delimiter, (&mut values[k..], &mut by[k..]));
        return (k + more, next);
    }
    shape_run_scalar(bytes, pos, s, delimiter, (values, by))
}

/// [`shape_run`] four cells at a time, while all four have the layout:
/// the 8-byte words of four cells in the lanes, checked (digits ≤ 9 where
/// the layout has digits, the dot where it has the dot) and combined as in
/// simdjson (pairs by `maddubs`, quads by `madd`, halves by `mul_epu32`;
/// the dot squeezed out first, as [`Shape::digits`] does), exact integers
/// below 10⁸ converted to f64.  Stops before the first four that don't all
/// fit, for the scalar loop to take on.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn shape_run_avx2(
    bytes: &[u8],
    mut pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    use std::arch::x86_64::*;
    let n = bytes.len();
    let count = values.len().min(by.len());
    let step = s.width + 1;
    let lanes = |x: u64| _mm256_set1_epi64x(x as i64);
    let ascii = lanes(0x3030_3030_3030_3030);
    let digits = lanes(s.digits);
    let dot_mask = lanes(0xff << (8 * s.int));
    let dot = lanes(u64::from(b'.') << (8 * s.int));
    let (low, high) = (lanes(s.low), lanes(!s.low));
    let nine = _mm256_set1_epi8(9);
    let tens = _mm256_set1_epi16(0x010a); // bytes 10, 1: b₀·10 + b₁
    let hundreds = _mm256_set1_epi32(0x0001_0064); // words 100, 1
    let ten_thousand = lanes(10_000);
    let shift = _mm_cvtsi32_si128((8 * (8 - (s.width - 1))) as i32);
    let even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
    let scale = _mm256_set1_pd(s.scale);
    let word = |p: usize| u64::from_le_bytes(bytes[p..p + 8].try_into().unwrap_or([0; 8])) as i64;
    let mut k = 0;
    // The fourth cell's word and delimiter must lie inside `bytes`.
    while k + 4 <= count && pos + 3 * step + 8 < n {
        let at = [pos, pos + step, pos + 2 * step, pos + 3 * step];
        if at.iter().any(|&p| bytes[p + s.width] != delimiter) {
            break;
        }
        let w = _mm256_setr_epi64x(word(at[0]), word(at[1]), word(at[2]), word(at[3]));
        let y = _mm256_xor_si256(w, ascii);
        let bad_digit = _mm256_and_si256(_mm256_subs_epu8(y, nine), digits);
        let bad_dot = _mm256_and_si256(_mm256_xor_si256(w, dot), dot_mask);
        if _mm256_testz_si256(_mm256_or_si256(bad_digit, bad_dot), _mm256_set1_epi8(-1)) == 0 {
            break;
        }
        let packed = _mm256_or_si256(
            _mm256_and_si256(y, low),
            _mm256_and_si256(_mm256_srli_epi64::<8>(y), high),
        );
        let v = _mm256_sll_epi64(packed, shift);
        let pairs = _mm256_maddubs_epi16(v, tens);
        let quads = _mm256_madd_epi16(pairs, hundreds);
        let eights = _mm256_add_epi64(
            _mm256_mul_epu32(quads, ten_thousand),
            _mm256_srli_epi64::<32>(quads),
        );
        let ints = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(eights, even));
        // SAFETY: k + 4 ≤ count ≤ both lengths.
        unsafe {
            _mm256_storeu_pd(values.as_mut_ptr().add(k), _mm256_cvtepi32_pd(ints));
            _mm256_storeu_pd(by.as_mut_ptr().add(k), scale);
        }
        pos += 4 * step;
        k += 4;
    }
    (k, pos)
}

/// [`shape_run`] one cell at a time: the reference.  A loop of its own, so
/// that its few values stay in registers (inside the general parser's loop
/// they didn't).
#[inline(never)]
fn shape_run_scalar(
    bytes: &[u8],
    mut pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    let n = bytes.len();
    let mut k = 0;
    for (slot, div) in values.iter_mut().zip(by.iter_mut()) {
        if pos + 8 >= n || bytes[pos + s.width] != delimiter {
            break;
        }
        let word = u64::from_le_bytes(bytes[pos..pos + 8].try_into().unwrap_or([0; 8]));
        let Some(m) = s.digits(word) else {
            break;
        };
        *slot = m;
        *div = s.scale;
        pos += s.width + 1;
        k += 1;
    }
    (k, pos)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "x86_64")]
    use super::shape_run_avx2;
    use super::{Shape, digits_value, fast_f64, leading_digits, parse_plain_row, shape_run_scalar};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// The eight-byte digit scan and value against byte-by-byte.
        #[test]
        fn swar_digits_equal_bytewise(bytes in proptest::array::uniform8(prop_oneof![
            4 => b'0'..=b'9',
            1 => any::<u8>(),
        ])) {
            let word = u64::from_le_bytes(bytes);
            let k = bytes.iter().take_while(|b| b.is_ascii_digit()).count();
            prop_assert_eq!(leading_digits(word), k);
            for j in 1..=k {
                let want = bytes[..j].iter().fold(0u64, |a, &b| a * 10 + u64::from(b - b'0'));
                prop_assert_eq!(digits_value(word, j), want);
            }
        }

        /// The AVX2 run (then the scalar tail, as `shape_run` does) equals
        /// the scalar run exactly — cells taken, where it stops, every value
        /// — on rows of one layout with a byte changed anywhere (so that
        /// runs stop at every position, on digits, dots and delimiters).
        #[test]
        fn layout_run_avx2_equals_scalar(
            int in 0usize..4,
            frac in 1usize..7,
            cells in 1usize..40,
            seed in any::<u64>(),
            hit in any::<usize>(),
            with in prop_oneof![Just(b'x'), Just(b','), Just(b'.'), Just(b'5'), Just(b'-')],
        ) {
            let int = int.min(7 - frac);
            #[cfg(target_arch = "x86_64")]
            if prism::simd::level() >= prism::simd::Level::Avx2 {
                let Some(shape) = Shape::new(int, frac) else {
                    return Err(TestCaseError::fail("a layout of at most 8 bytes"));
                };
                let mut state = seed;
                let mut row = String::new();
                for c in 0..cells {
                    let mut cell = String::new();
                    for i in 0..int + frac {
                        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                        if i == int {
                            cell.push('.');
                        }
                        cell.push(char::from(b'0' + (state >> 60) as u8 % 10));
                    }
                    if c > 0 {
                        row.push(',');
                    }
                    row.push_str(&cell);
                }
                row.push_str(",0");
                let mut bytes = row.into_bytes();
                let at = hit % bytes.len();
                bytes[at] = with;
                let run = |simd: bool| {
                    let (mut values, mut by) = (vec![-1.0f64; cells], vec![-1.0f64; cells]);
                    let (k, pos) = if simd {
                        // SAFETY: the level says the CPU has AVX2.
                        let (k, pos) = unsafe {
                            shape_run_avx2(&bytes, 0, shape, b',', (&mut values, &mut by))
                        };
                        let (more, pos) = shape_run_scalar(&bytes, pos, shape, b',', (&mut values[k..], &mut by[k..]));
                        (k + more, pos)
                    } else {
                        shape_run_scalar(&bytes, 0, shape, b',', (&mut values, &mut by))
                    };
                    (k, pos, values.iter().chain(&by).map(|v| v.to_bits()).collect::<Vec<_>>())
                };
                prop_assert_eq!(run(true), run(false));
            }
        }

        /// Rows whose cells mostly share one layout (the learnt-layout path),
        /// with odd cells between, parse to the bits of `str::parse`.
        #[test]
        fn shared_layout_rows_equal_std_parse(
            int in 0usize..5,
            frac in 0usize..8,
            seeds in proptest::collection::vec(any::<u64>(), 2..12),
            odd in proptest::collection::vec("[-+ ]?[0-9]{0,9}(\\.[0-9]{0,9})?", 0..3),
        ) {
            let mut cells: Vec<String> = seeds
                .iter()
                .map(|s| {
                    let digits = format!("{:016}", s % 10_000_000_000_000_000);
                    format!("{}.{}", &digits[..int], &digits[8..8 + frac])
                })
                .collect();
            for (k, o) in odd.iter().enumerate() {
                let at = (k * 7) % cells.len();
                cells[at] = o.clone();
            }
            let row = cells.join(",");
            let mut got = vec![0.0; cells.len()];
            if parse_plain_row(row.as_bytes(), b',', &mut got, &mut vec![0.0; cells.len()]) {
                for (c, g) in cells.iter().zip(&got) {
                    let want: f64 = c.trim().parse().unwrap();
                    prop_assert_eq!(g.to_bits(), want.to_bits(), "{} in {}", c, row);
                }
            } else {
                prop_assert!(cells.iter().any(|c| {
                    let digits = c.bytes().filter(u8::is_ascii_digit).count();
                    digits == 0 || digits > 15 || c.contains("+ ") || c.contains("- ")
                }), "{}", row);
            }
        }

        /// Rows of decimals (and near misses) parse to the bits of
        /// `str::parse`, or go to the general parser.
        #[test]
        fn plain_rows_equal_std_parse(
            cells in proptest::collection::vec("[-+]?[0-9]{0,4}(\\.[0-9]{0,18})?([eE][0-9])?", 1..6),
            pad in " ?",
        ) {
            let row = cells.iter().map(|c| format!("{pad}{c}")).collect::<Vec<_>>().join(",");
            let mut got = vec![0.0; cells.len()];
            if parse_plain_row(row.as_bytes(), b',', &mut got, &mut vec![0.0; cells.len()]) {
                for (c, g) in cells.iter().zip(&got) {
                    let want: f64 = c.parse().unwrap();
                    prop_assert_eq!(g.to_bits(), want.to_bits(), "{} in {}", c, row);
                }
            } else {
                // Only cells the fast path must not take are refused.
                prop_assert!(cells.iter().any(|c| {
                    let digits = c.bytes().filter(u8::is_ascii_digit).count();
                    digits == 0 || digits > 15 || c.contains(['e', 'E'])
                }), "{}", row);
            }
        }
    }

    /// The AVX2 run does take a whole row of one layout (all but the last
    /// few cells, which the scalar loop finishes), to the bits of
    /// `str::parse`.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn layout_run_avx2_takes_whole_rows() {
        if prism::simd::level() < prism::simd::Level::Avx2 {
            return;
        }
        let cells: Vec<String> = (0..81)
            .map(|i| format!("0.{:06}", (i * 7919 + 13) % 1_000_000))
            .collect();
        let row = cells.join(",");
        let shape = Shape::new(1, 6).expect("an 8-byte layout");
        let (mut values, mut by) = (vec![0.0; 80], vec![0.0; 80]);
        // SAFETY: the level says the CPU has AVX2.
        let (k, _) =
            unsafe { shape_run_avx2(row.as_bytes(), 0, shape, b',', (&mut values, &mut by)) };
        assert!(k >= 76, "{k} cells");
        for (i, (v, b)) in values.iter().zip(&by).take(k).enumerate() {
            let want: f64 = cells[i].parse().expect("a number");
            assert_eq!((v / b).to_bits(), want.to_bits(), "cell {i}");
        }
    }

    #[test]
    fn plain_rows() {
        let mut v = [0.0; 3];
        assert!(parse_plain_row(
            b"0.5, -1.25 ,3",
            b',',
            &mut v,
            &mut [0.0; 3]
        ));
        assert_eq!(v, [0.5, -1.25, 3.0]);
        assert!(parse_plain_row(b"1\t2\t3", b'\t', &mut v, &mut [0.0; 3]));
        assert_eq!(v, [1.0, 2.0, 3.0]);
        for bad in [
            &b"1,2"[..],
            b"1,2,3,4",
            b"1,,3",
            b"1,2,x",
            b"1,2,3,",
            b"1e2,2,3",
            b"1;2;3",
        ] {
            assert!(
                !parse_plain_row(bad, b',', &mut v, &mut [0.0; 3]),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn fast_path_equals_std_parse() {
        let mut state: u64 = 1;
        for i in 0..200_000u64 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let digits = 1 + (i % 15) as usize;
            let m = (state >> 8) % 10u64.pow(digits as u32);
            let text = format!("{m:0digits$}");
            let dot = (state >> 3) as usize % (digits + 1);
            let (a, b) = text.split_at(dot);
            let s = if i % 3 == 0 {
                format!("-{a}.{b}")
            } else {
                format!("{a}.{b}")
            };
            let want: f64 = s.parse().unwrap();
            assert_eq!(
                fast_f64(s.as_bytes()).map(f64::to_bits),
                Some(want.to_bits()),
                "{s}"
            );
            let mut v = [0.0];
            assert!(
                parse_plain_row(s.as_bytes(), b',', &mut v, &mut [0.0]),
                "{s}"
            );
            assert_eq!(v[0].to_bits(), want.to_bits(), "{s}");
        }
        for s in ["0.375522", "1", "3.", ".5", "+2.25", "-0", "100"] {
            assert_eq!(fast_f64(s.as_bytes()), s.parse().ok(), "{s}");
        }
        for s in [
            "",
            ".",
            "-",
            "1e3",
            "nan",
            "inf",
            "1.2.3",
            "1,2",
            "12345678901234567",
        ] {
            assert_eq!(fast_f64(s.as_bytes()), None, "{s}");
        }
    }
}
