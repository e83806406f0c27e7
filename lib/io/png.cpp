// placeholder, replaced by facet_io work
namespace facet::io {}
