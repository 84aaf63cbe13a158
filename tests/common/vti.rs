//! A minimal reader of the `.vti` files kfvs writes
//! (`kfvs::output::write_cells_vti`): attributes by name, raw UInt64-headed
//! appended blocks.

use std::path::Path;

/// What a `.vti` file holds: the XML before the appended data, and each
/// array's name, components and values.
pub struct Vti {
    pub header: String,
    pub arrays: Vec<(String, usize, Vec<f64>)>,
}

impl Vti {
    /// The first tag of the header that starts with `name`.
    pub fn tag(&self, name: &str) -> &str {
        let found = self.header.split('<').find(|t| t.starts_with(name));
        found.unwrap_or_else(|| panic!("{name} in {}", self.header))
    }

    /// The values of the array `name`.
    pub fn array(&self, name: &str) -> &[f64] {
        let found = self.arrays.iter().find(|a| a.0 == name);
        &found.unwrap_or_else(|| panic!("array {name}")).2
    }
}

/// The value of attribute `name` in `tag`.
pub fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
    let key = format!(" {name}=\"");
    let start = tag.find(&key).unwrap_or_else(|| panic!("{name} in {tag}")) + key.len();
    let len = tag[start..].find('"').unwrap();
    &tag[start..start + len]
}

pub fn read_vti(path: &Path) -> Vti {
    let bytes = std::fs::read(path).unwrap();
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .unwrap();
    let underscore = at + bytes[at..].iter().position(|&b| b == b'_').unwrap();
    let header = String::from_utf8(bytes[..at].to_vec()).unwrap();
    let data = &bytes[underscore + 1..];
    let mut arrays = Vec::new();
    for tag in header
        .split('<')
        .filter(|t| t.contains("format=\"appended\""))
    {
        let offset: usize = attr(tag, "offset").parse().unwrap();
        let comps = if tag.contains("NumberOfComponents") {
            attr(tag, "NumberOfComponents").parse().unwrap()
        } else {
            1
        };
        let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
        let values: Vec<f64> = data[offset + 8..offset + 8 + len]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        arrays.push((attr(tag, "Name").to_string(), comps, values));
    }
    // The file ends right after the last block.
    let (_, c, last) = arrays.last().unwrap();
    let end: usize = header
        .split('<')
        .filter(|t| t.contains("format=\"appended\""))
        .map(|t| attr(t, "offset").parse::<usize>().unwrap())
        .max()
        .unwrap()
        + 8
        + 8 * last.len();
    assert_eq!(last.len() % c, 0);
    assert_eq!(&data[end..], b"\n  </AppendedData>\n</VTKFile>\n");
    Vti { header, arrays }
}
